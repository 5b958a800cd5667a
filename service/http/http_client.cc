#include "service/http/http_client.h"

#include <httplib.h>

namespace ra::service {

Result<int> PostJson(const OutgoingPost& post) {
  httplib::Client client(post.origin);
  const auto sec = static_cast<time_t>(post.timeout_s);
  const auto usec = static_cast<time_t>((post.timeout_s - static_cast<double>(sec)) * 1e6);
  client.set_connection_timeout(sec, usec);
  client.set_read_timeout(sec, usec);
  client.set_write_timeout(sec, usec);
  client.set_follow_location(false);
  client.set_keep_alive(false);
  httplib::Headers headers;
  for (const auto& [k, v] : post.headers) headers.emplace(k, v);
  auto res = client.Post(post.path.c_str(), headers, post.body, "application/json");
  if (!res) return MakeError(ErrorKind::kIo, "webhook_transport", httplib::to_string(res.error()));
  return res->status;
}

}  // namespace ra::service
