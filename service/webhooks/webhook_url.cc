#include "service/webhooks/webhook_url.h"

#include <algorithm>
#include <cctype>
#include <charconv>

#include "service/http/ascii_lower.h"

namespace ra::service {
namespace {

bool HostChar(char c) {
  return std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '.' || c == '_';
}

}  // namespace

std::string WebhookUrl::origin() const {
  const bool v6 = host.find(':') != std::string::npos;
  return scheme + "://" + (v6 ? "[" + host + "]" : host) + ":" + std::to_string(port);
}

Result<WebhookUrl> ParseWebhookUrl(const std::string& url, const std::string& field) {
  if (url.size() > kMaxWebhookUrl) return FieldError(field, "is longer than 2048 bytes");
  WebhookUrl out;
  const std::size_t sep = url.find("://");
  if (sep == std::string::npos) return FieldError(field, "must be an absolute http:// or https:// URL");
  out.scheme = AsciiLower(url.substr(0, sep));
  if (out.scheme != "http" && out.scheme != "https") return FieldError(field, "scheme must be http or https");
  std::string rest = url.substr(sep + 3);
  if (rest.find('#') != std::string::npos) return FieldError(field, "must not have a fragment");
  const std::size_t slash = rest.find_first_of("/?");
  std::string authority = rest.substr(0, slash);
  out.path = slash == std::string::npos ? "/" : rest.substr(slash);
  if (out.path[0] == '?') out.path = "/" + out.path;
  if (authority.find('@') != std::string::npos) return FieldError(field, "must not carry user info");
  std::string port_text;
  if (!authority.empty() && authority[0] == '[') {
    const std::size_t close = authority.find(']');
    if (close == std::string::npos) return FieldError(field, "has an unterminated IPv6 literal");
    out.host = AsciiLower(authority.substr(1, close - 1));
    if (close + 1 < authority.size()) {
      if (authority[close + 1] != ':') return FieldError(field, "has junk after the IPv6 literal");
      port_text = authority.substr(close + 2);
    }
  } else {
    const std::size_t colon = authority.find(':');
    out.host = AsciiLower(authority.substr(0, colon));
    if (colon != std::string::npos) port_text = authority.substr(colon + 1);
    if (!std::all_of(out.host.begin(), out.host.end(), HostChar)) return FieldError(field, "has an invalid host");
  }
  if (out.host.empty()) return FieldError(field, "has no host");
  out.port = out.scheme == "https" ? 443 : 80;
  if (!port_text.empty()) {
    const auto [end, ec] = std::from_chars(port_text.data(), port_text.data() + port_text.size(), out.port);
    if (ec != std::errc() || end != port_text.data() + port_text.size() || out.port < 1 || out.port > 65535) {
      return FieldError(field, "has an invalid port");
    }
  }
  for (const char c : out.path) {
    if (static_cast<unsigned char>(c) <= 0x20 || c == 0x7f) return FieldError(field, "path has spaces or control characters");
  }
  return out;
}

bool Allowed(const WebhookUrl& url, const std::vector<std::string>& allow) {
  for (const std::string& raw : allow) {
    const std::string entry = AsciiLower(raw);
    if (entry == url.host) return true;
    const std::size_t colon = entry.rfind(':');
    if (colon == std::string::npos) continue;
    std::string host = entry.substr(0, colon);
    if (host.size() >= 2 && host.front() == '[' && host.back() == ']') host = host.substr(1, host.size() - 2);
    if (host == url.host && entry.substr(colon + 1) == std::to_string(url.port)) return true;
  }
  return false;
}

Result<std::string> ReadNotify(const nlohmann::json& notify, const std::vector<std::string>& allow) {
  if (!notify.is_object()) return FieldError("notify", "must be an object {\"url\": \"http://…\"}");
  for (const auto& [key, _] : notify.items()) {
    if (key != "url") return FieldError("notify." + key, "unknown key (expected url)");
  }
  if (!notify.contains("url") || !notify["url"].is_string()) return FieldError("notify.url", "must be a URL string");
  const std::string url = notify["url"].get<std::string>();
  RA_ASSIGN_OR_RETURN(auto parsed, ParseWebhookUrl(url));
  if (allow.empty()) {
    return FieldError("notify.url", "webhooks are off on this server (it was started without --webhook-allow)");
  }
  if (!Allowed(parsed, allow)) {
    return FieldError("notify.url", "destination " + parsed.host + ":" + std::to_string(parsed.port) +
                                        " is not in this server's webhook allowlist");
  }
  return url;
}

}  // namespace ra::service
