// GET /healthz, GET /v1/limits and GET /metrics.
#include "service/http/api_error.h"
#include "service/handlers.h"
#include "service/jobs/work_caps.h"

namespace ra::service {

HttpResponse GetHealth(ServiceContext& ctx, const HttpRequest&) {
  const auto ping = ctx.store.Ping();
  nlohmann::json kinds = ctx.kinds.Names();
  nlohmann::json body = {
      {"status", ping ? (ctx.shutting_down.load() ? "shutting_down" : "ok") : "degraded"},
      {"version", "0.1.0"},
      {"store", {{"backend", ctx.store.Backend()}, {"schema_version", ctx.store.SchemaVersion()}, {"ok", ping.has_value()}}},
      {"kinds", kinds},
      {"workers", ctx.config.workers},
      {"executor", ctx.workers.Describe()},
      {"auth", !ctx.config.token.empty()}};
  return JsonResponse(ping && !ctx.shutting_down.load() ? 200 : 503, body);
}

// What a request may ask for: the per-field caps, the estimated-work totals and the
// HTTP bounds, so a client can size its jobs before submitting them.
HttpResponse GetLimits(ServiceContext& ctx, const HttpRequest&) {
  const auto& c = ctx.config;
  nlohmann::json jobs = LimitsJson(c.limits);
  nlohmann::json http = {{"max_body_bytes", c.http.max_body_bytes},
                         {"max_head_bytes", c.http.max_head_bytes},
                         {"max_headers", c.http.max_headers},
                         {"head_timeout_s", c.http.head_timeout_s},
                         {"body_timeout_s", c.http.body_timeout_s},
                         {"max_json_depth", 64}};
  nlohmann::json queue = {{"max_queued", c.max_queue}, {"max_wait_s", c.max_wait_s}};
  return JsonResponse(200, {{"jobs", jobs}, {"http", http}, {"queue", queue}});
}

HttpResponse GetMetrics(ServiceContext& ctx, const HttpRequest&) {
  auto counts = ctx.store.CountJobs();
  auto queued = ctx.store.CountQueued();
  HttpResponse r;
  r.content_type = "text/plain; version=0.0.4; charset=utf-8";
  r.body = ctx.metrics.Render(counts ? *counts : std::vector<JobCount>{}, queued ? *queued : 0);
  return r;
}

}  // namespace ra::service
