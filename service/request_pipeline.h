// What every request goes through, in order: a request id (X-Request-Id, echoed back),
// refusals from the HTTP layer (413, 400) as JSON errors, routing (404 / 405 with
// Allow), the bearer token on mutating routes (401), the handler, then one structured
// log line and the metrics (count by status, latency histogram by route).
#pragma once

#include <atomic>
#include <cstdint>
#include <string>

#include "service/http_message.h"
#include "service/metrics.h"
#include "service/router.h"

namespace ra::service {

class RequestPipeline {
 public:
  RequestPipeline(const Router& router, Metrics& metrics, std::string token, std::size_t max_body_bytes);

  HttpResponse Handle(HttpRequest& request);

 private:
  HttpResponse Dispatch(HttpRequest& request, const Route*& route);
  std::string NextRequestId();

  const Router& router_;
  Metrics& metrics_;
  std::string token_;
  std::size_t max_body_bytes_;
  std::vector<int> slots_;  // metrics slot per route index
  std::string id_prefix_;
  std::atomic<std::uint64_t> counter_{0};
};

}  // namespace ra::service
