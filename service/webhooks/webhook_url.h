// Webhook destinations: `notify: {"url": …}` is parsed here and checked against the
// server's allowlist (--webhook-allow HOST or HOST:PORT) at submission, so the server
// never sends a request to an address its operator did not allow.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "common/error.h"

namespace ra::service {

struct WebhookUrl {
  std::string scheme;  // http | https
  std::string host;    // lower-case; IPv6 literals without brackets
  int port = 0;        // explicit or the scheme's default
  std::string path;    // "/" when absent; query kept
  std::string origin() const;  // "scheme://host:port" (brackets for IPv6)
};

inline constexpr std::size_t kMaxWebhookUrl = 2048;

// http(s)://host[:port][/path]; no user info, no fragment. kInvalidArgument naming `field`.
Result<WebhookUrl> ParseWebhookUrl(const std::string& url, const std::string& field = "notify.url");

// An allowlist entry "host" allows any port of host; "host:port" only that port.
bool Allowed(const WebhookUrl& url, const std::vector<std::string>& allow);

// A request's `notify` value → its URL, or a 422 naming notify / notify.url (unknown
// keys, not allowed, webhooks off when the allowlist is empty).
Result<std::string> ReadNotify(const nlohmann::json& notify, const std::vector<std::string>& allow);

}  // namespace ra::service
