#include "service/http/origin_policy.h"

#include <algorithm>
#include <cctype>

#include "service/http/api_error.h"
#include "service/http/ascii_lower.h"

namespace ra::service {
namespace {

// "host:port" / "[v6]:port" / "host" → (host, port or -1 when absent or bad).
std::pair<std::string, int> SplitHostPort(std::string_view s) {
  std::string_view host = s;
  std::string_view port;
  if (s.starts_with('[')) {
    const auto close = s.find(']');
    if (close == std::string_view::npos) return {"", -2};
    host = s.substr(0, close + 1);
    if (close + 1 < s.size()) {
      if (s[close + 1] != ':') return {"", -2};
      port = s.substr(close + 2);
    }
  } else if (const auto colon = s.rfind(':'); colon != std::string_view::npos) {
    host = s.substr(0, colon);
    port = s.substr(colon + 1);
  }
  if (port.empty()) return {AsciiLower(host), -1};
  int p = 0;
  for (char c : port) {
    if (!std::isdigit(static_cast<unsigned char>(c)) || p > 65535) return {"", -2};
    p = p * 10 + (c - '0');
  }
  return {AsciiLower(host), p};
}

HttpResponse Forbidden(std::string message) {
  return ErrorResponse(403, "forbidden", std::move(message));
}

}  // namespace

bool IsLoopbackHost(std::string_view host) {
  const std::string h = AsciiLower(host);
  return h == "localhost" || h == "::1" || h == "[::1]" || h.starts_with("127.");
}

bool OriginPolicy::IsOurHost(std::string_view host_header) const {
  const auto [host, port] = SplitHostPort(host_header);
  if (port == -2 || host.empty()) return false;
  const int ours = port_ ? port_->load() : 0;
  if (port >= 0 && ours != 0 && port != ours) return false;
  if (port < 0 && ours != 80 && ours != 0) return false;
  return IsLoopbackHost(host) || host == AsciiLower(bind_host_);
}

std::optional<HttpResponse> OriginPolicy::Check(const HttpRequest& req) const {
  const auto host = req.Header("host");
  if (!host || !IsOurHost(*host)) {
    return Forbidden("the Host header '" + std::string(host.value_or("")) +
                     "' does not name this server; without a token, changes are accepted only for "
                     "127.0.0.1, localhost or the bound address");
  }
  if (const auto site = req.Header("sec-fetch-site"); site && *site == "cross-site") {
    return Forbidden("cross-site requests may not change anything on a server without a token");
  }
  if (const auto origin = req.Header("origin")) {
    const std::string o = AsciiLower(*origin);
    if (!o.starts_with("http://") || !IsOurHost(std::string_view(o).substr(7))) {
      return Forbidden("requests from origin '" + std::string(*origin) +
                       "' may not change anything on a server without a token (start it with --token)");
    }
  }
  return std::nullopt;
}

}  // namespace ra::service
