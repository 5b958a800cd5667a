// The one outgoing HTTP request the service makes: a webhook POST. httplib's client is
// hidden here like its server is in http_server.cc. Redirects are not followed (a
// redirect could lead outside the allowlist).
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "common/error.h"

namespace ra::service {

struct OutgoingPost {
  std::string origin;  // "http://127.0.0.1:9000" (WebhookUrl::origin)
  std::string path;    // "/hook?x=1"
  std::vector<std::pair<std::string, std::string>> headers;
  std::string body;    // JSON
  double timeout_s = 5;  // connect, read and write each
};

// The response status, or kIo with the transport error (refused, timeout, TLS).
Result<int> PostJson(const OutgoingPost& post);

}  // namespace ra::service
