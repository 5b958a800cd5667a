// GET /healthz, /v1/limits, /v1/workers and /metrics.
#include <algorithm>

#include "common/version.h"
#include "service/http/api_error.h"
#include "service/handlers.h"
#include "service/http/store_metrics.h"
#include "service/jobs/work_caps.h"
#include "service/store/time_util.h"

namespace ra::service {

HttpResponse GetHealth(ServiceContext& ctx, const HttpRequest&) {
  const auto ping = ctx.store.Ping();
  nlohmann::json kinds = ctx.kinds.Names();
  nlohmann::json store = {
      {"backend", ctx.store.Backend()}, {"schema_version", ctx.store.SchemaVersion()}, {"ok", ping.has_value()}};
  // Only from a store that answered: a probe of a store that is down must not wait twice.
  if (ping) {
    if (auto stats = ctx.store.Stats()) {
      store["size_bytes"] = stats->disk_bytes;
      const std::chrono::system_clock::time_point last{std::chrono::milliseconds(stats->last_gc_ms)};
      store["last_gc"] = stats->last_gc_ms > 0 ? nlohmann::json(FormatRfc3339(last)) : nlohmann::json(nullptr);
    }
  }
  nlohmann::json body = {
      {"status", ping ? (ctx.shutting_down.load() ? "shutting_down" : "ok") : "degraded"},
      {"version", Version()},
      {"store", store},
      {"kinds", kinds},
      {"workers", ctx.config.workers},
      {"executor", ctx.workers.Describe()},
      {"auth", !ctx.config.token.empty()},
      {"read_auth", !ctx.config.read_token.empty()}};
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
                         {"max_connections", c.http.max_connections},
                         {"max_client_connections", c.http.max_client_connections},
                         {"max_json_depth", 64}};
  nlohmann::json queue = {{"max_queued", c.max_queue}, {"max_wait_s", c.max_wait_s}};
  return JsonResponse(200, {{"jobs", jobs}, {"http", http}, {"queue", queue}, {"compare", CompareLimitsJson(c.limits)}});
}

// Live worker processes, on any host, as they last reported themselves: a worker whose
// row was not renewed within the lease (at least 5 s) is not listed.
HttpResponse GetWorkers(ServiceContext& ctx, const HttpRequest&) {
  const double live_within_s = std::max(5.0, ctx.config.process.lease_s);
  auto workers = ctx.store.ListWorkers(live_within_s);
  if (!workers) return ErrorResponse(workers.error());
  nlohmann::json list = nlohmann::json::array();
  int slots = 0, running = 0;
  for (const auto& w : *workers) {
    slots += w.concurrency;
    running += w.running;
    list.push_back({{"id", w.id},
                    {"host", w.host},
                    {"pid", w.pid},
                    {"state", w.state},
                    {"concurrency", w.concurrency},
                    {"running", w.running},
                    {"load", w.concurrency > 0 ? static_cast<double>(w.running) / w.concurrency : 0.0},
                    {"load_avg_1m", w.load_avg},
                    {"started_at", w.started_at},
                    {"last_heartbeat", w.heartbeat_at},
                    {"heartbeat_age_s", w.heartbeat_age_s}});
  }
  return JsonResponse(200, {{"workers", list},
                            {"count", list.size()},
                            {"slots", slots},
                            {"running", running},
                            {"live_within_s", live_within_s},
                            {"store", ctx.store.Backend()}});
}

HttpResponse GetMetrics(ServiceContext& ctx, const HttpRequest&) {
  auto counts = ctx.store.CountJobs();
  auto queued = ctx.store.CountQueued();
  HttpResponse r;
  r.content_type = "text/plain; version=0.0.4; charset=utf-8";
  r.body = ctx.metrics.Render(counts ? *counts : std::vector<JobCount>{}, queued ? *queued : 0);
  if (auto stats = ctx.store.Stats()) r.body += RenderStoreMetrics(*stats);
  return r;
}

}  // namespace ra::service
