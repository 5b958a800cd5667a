// The route table: every method and path the service answers, in one place (llama.cpp's
// server.cpp is the model). The position of a route is its /metrics slot; the OpenAPI
// test compares this table with api_spec/openapi.yaml.
#include "service/routes.h"

#include <memory>

#include "service/handlers.h"

namespace ra::service {

void RegisterAllRoutes(Router& router, ServiceContext& ctx) {
  using Handler = HttpResponse (*)(ServiceContext&, const HttpRequest&);
  const auto on = [&ctx](Handler handler) {
    return [&ctx, handler](const HttpRequest& req) { return handler(ctx, req); };
  };
  const RouteOptions kMutating{.mutating = true};  // needs the bearer token when one is set
  const RouteOptions kOpen{.open = true};  // any Host, no read token: probes and static files
  auto models = std::make_shared<ModelCache>(ctx.store);
  auto plots = MakePlotState(ctx);
  const auto act = [models](const HttpRequest& req) { return ActModel(*models, req); };
  const auto plot = [plots](const HttpRequest& req) { return GetPlot(*plots, req); };

  //         method    path                              handler
  router.Add("GET",    "/healthz",                       on(GetHealth), kOpen);
  router.Add("GET",    "/v1/limits",                     on(GetLimits));
  router.Add("GET",    "/v1/workers",                    on(GetWorkers));
  router.Add("GET",    "/metrics",                       on(GetMetrics));
  router.Add("POST",   "/v1/validate",                   on(Validate));
  router.Add("POST",   "/v1/rewards",                    on(CreateReward), kMutating);
  router.Add("GET",    "/v1/rewards",                    on(ListRewards));
  router.Add("GET",    "/v1/rewards/{id}",               on(GetReward));
  router.Add("DELETE", "/v1/rewards/{id}",               on(DeleteReward), kMutating);
  router.Add("POST",   "/v1/jobs",                       on(SubmitJob), kMutating);
  router.Add("GET",    "/v1/jobs",                       on(ListJobs));
  router.Add("GET",    "/v1/jobs/{id}",                  on(GetJob));
  router.Add("POST",   "/v1/jobs/{id}/cancel",           on(CancelJob), kMutating);
  router.Add("GET",    "/v1/jobs/{id}/artifacts",        on(ListArtifacts));
  router.Add("GET",    "/v1/jobs/{id}/artifacts/{name}", on(GetJobArtifact));
  router.Add("GET",    "/v1/artifacts/{id}",             on(GetArtifact));
  router.Add("POST",   "/v1/models/{id}/act",            act);
  router.Add("GET",    "/v1/jobs/{id}/verdict",          on(GetVerdict));
  router.Add("GET",    "/v1/jobs/{id}/webhooks",         on(ListJobWebhooks));
  router.Add("GET",    "/",                              on(ServeAsset), kOpen);
  router.Add("GET",    "/assets/{name}",                 on(ServeAsset), kOpen);
  router.Add("GET",    "/v1/jobs/{id}/plots/{name}.svg", plot);
  router.Add("POST",   "/v1/compare",                    on(Compare));
  router.Add("DELETE", "/v1/jobs/{id}",                  on(DeleteJob), kMutating);
  router.Add("POST",   "/v1/jobs/{id}/pin",              on(PinJob), kMutating);
  router.Add("DELETE", "/v1/jobs/{id}/pin",              on(UnpinJob), kMutating);
}

}  // namespace ra::service
