#include "service/request_pipeline.h"

#include <chrono>
#include <random>

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include "service/api_error.h"
#include "service/auth.h"

namespace ra::service {
namespace {

bool AcceptableRequestId(std::string_view id) {
  if (id.empty() || id.size() > 64) return false;
  for (char c : id) {
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.')) return false;
  }
  return true;
}

void AddRequestId(HttpResponse& r, const std::string& id) {
  r.SetHeader("X-Request-Id", id);
  // Error bodies carry it too, so a pasted error can be found in the logs.
  if (r.status >= 400 && r.content_type == "application/json" && r.body.size() > 12 &&
      r.body.compare(0, 10, "{\"error\":{") == 0 && r.body.ends_with("}}")) {
    r.body.insert(r.body.size() - 2, ",\"request_id\":\"" + id + "\"");
  }
}

}  // namespace

RequestPipeline::RequestPipeline(const Router& router, Metrics& metrics, std::string token,
                                 std::size_t max_body_bytes)
    : router_(router), metrics_(metrics), token_(std::move(token)), max_body_bytes_(max_body_bytes) {
  for (const Route& r : router_.routes()) slots_.push_back(metrics_.AddRoute(r.method, r.pattern));
  std::random_device rd;
  id_prefix_ = fmt::format("{:08x}", rd());
}

std::string RequestPipeline::NextRequestId() {
  return fmt::format("{}-{:x}", id_prefix_, counter_.fetch_add(1, std::memory_order_relaxed));
}

HttpResponse RequestPipeline::Dispatch(HttpRequest& req, const Route*& route) {
  if (req.adapter_status == 413) {
    return ErrorResponse(413, "payload_too_large",
                         fmt::format("the request body is over this server's limit of {} bytes", max_body_bytes_));
  }
  if (req.adapter_status != 0) {
    return ErrorResponse(req.adapter_status, req.adapter_status >= 500 ? "internal" : "bad_request",
                         "the HTTP request was malformed or refused");
  }
  Router::Match m = router_.Find(req);
  if (m.outcome == Router::Outcome::kNotFound) {
    return ErrorResponse(404, "not_found", "no route for " + req.method + " " + req.path);
  }
  if (m.outcome == Router::Outcome::kMethodNotAllowed) {
    HttpResponse r = ErrorResponse(405, "method_not_allowed", req.method + " is not allowed on " + req.path);
    r.SetHeader("Allow", m.allow);
    return r;
  }
  route = m.route;
  if (m.route->options.mutating && !token_.empty()) {
    const auto auth = req.Header("authorization");
    if (!auth || !BearerMatches(*auth, token_)) {
      HttpResponse r = ErrorResponse(401, "unauthorized",
                                     "this route needs 'Authorization: Bearer <token>' with the server's token");
      r.SetHeader("WWW-Authenticate", "Bearer realm=\"rewardaudit\"");
      return r;
    }
  }
  return m.route->handler(req);
}

HttpResponse RequestPipeline::Handle(HttpRequest& req) {
  const auto start = std::chrono::steady_clock::now();
  const auto given = req.Header("x-request-id");
  req.request_id = given && AcceptableRequestId(*given) ? std::string(*given) : NextRequestId();
  const Route* route = nullptr;
  HttpResponse r = Dispatch(req, route);
  const int slot = route ? slots_[static_cast<std::size_t>(route->index)] : -1;
  AddRequestId(r, req.request_id);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  metrics_.ObserveRequest(slot, r.status, seconds);
  const auto level = r.status >= 500 ? spdlog::level::warn : spdlog::level::info;
  if (spdlog::should_log(level)) {
    spdlog::log(level, "event=request request_id={} method={} path=\"{}\" route=\"{}\" status={} latency_ms={:.3f} bytes={}",
                req.request_id, req.method, req.path,
                route ? std::string_view(route->pattern) : std::string_view("unmatched"),
                r.status, seconds * 1e3, r.body.size());
  }
  return r;
}

}  // namespace ra::service
