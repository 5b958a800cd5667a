// GET /healthz and GET /metrics.
#include "service/api_error.h"
#include "service/handlers.h"

namespace ra::service {

void RegisterSystemRoutes(Router& router, ServiceContext& ctx) {
  router.Add("GET", "/healthz", [&ctx](const HttpRequest&) {
    const auto ping = ctx.store.Ping();
    nlohmann::json kinds = ctx.kinds.Names();
    nlohmann::json body = {
        {"status", ping ? (ctx.shutting_down.load() ? "shutting_down" : "ok") : "degraded"},
        {"version", "0.1.0"},
        {"store", {{"backend", ctx.store.Backend()}, {"schema_version", ctx.store.SchemaVersion()}, {"ok", ping.has_value()}}},
        {"kinds", kinds},
        {"workers", ctx.config.workers},
        {"auth", !ctx.config.token.empty()}};
    return JsonResponse(ping && !ctx.shutting_down.load() ? 200 : 503, body);
  });

  router.Add("GET", "/metrics", [&ctx](const HttpRequest&) {
    auto counts = ctx.store.CountJobs();
    auto queued = ctx.store.CountQueued();
    HttpResponse r;
    r.content_type = "text/plain; version=0.0.4; charset=utf-8";
    r.body = ctx.metrics.Render(counts ? *counts : std::vector<JobCount>{}, queued ? *queued : 0);
    return r;
  });
}

}  // namespace ra::service
