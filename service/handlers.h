// The request handlers, one file per resource (api/handlers_<resource>.cc,
// ui/handlers_<resource>.cc); routes.cc binds each to its method and path. A handler
// validates and answers; long work is enqueued for the workers (jobs/).
#pragma once

#include <memory>

#include "service/api/model_cache.h"
#include "service/http/http_message.h"
#include "service/service_context.h"

namespace ra::service {

// api/handlers_system.cc
HttpResponse GetHealth(ServiceContext& ctx, const HttpRequest& req);
HttpResponse GetLimits(ServiceContext& ctx, const HttpRequest& req);
HttpResponse GetWorkers(ServiceContext& ctx, const HttpRequest& req);
HttpResponse GetMetrics(ServiceContext& ctx, const HttpRequest& req);

// api/handlers_rewards.cc
HttpResponse Validate(ServiceContext& ctx, const HttpRequest& req);
HttpResponse CreateReward(ServiceContext& ctx, const HttpRequest& req);
HttpResponse ListRewards(ServiceContext& ctx, const HttpRequest& req);
HttpResponse GetReward(ServiceContext& ctx, const HttpRequest& req);
HttpResponse DeleteReward(ServiceContext& ctx, const HttpRequest& req);

// api/handlers_jobs.cc
HttpResponse SubmitJob(ServiceContext& ctx, const HttpRequest& req);
HttpResponse ListJobs(ServiceContext& ctx, const HttpRequest& req);
HttpResponse GetJob(ServiceContext& ctx, const HttpRequest& req);
HttpResponse CancelJob(ServiceContext& ctx, const HttpRequest& req);

// api/handlers_retention.cc
HttpResponse DeleteJob(ServiceContext& ctx, const HttpRequest& req);
HttpResponse PinJob(ServiceContext& ctx, const HttpRequest& req);
HttpResponse UnpinJob(ServiceContext& ctx, const HttpRequest& req);

// api/handlers_artifacts.cc
HttpResponse ListArtifacts(ServiceContext& ctx, const HttpRequest& req);
HttpResponse GetJobArtifact(ServiceContext& ctx, const HttpRequest& req);
HttpResponse GetArtifact(ServiceContext& ctx, const HttpRequest& req);
HttpResponse ActModel(ModelCache& models, const HttpRequest& req);

// api/handlers_gate.cc
HttpResponse GetVerdict(ServiceContext& ctx, const HttpRequest& req);

// api/handlers_compare.cc: POST /v1/compare (issue 26), synchronous and capped.
HttpResponse Compare(ServiceContext& ctx, const HttpRequest& req);
nlohmann::json CompareLimitsJson(const JobLimits& limits);  // the caps, for GET /v1/limits

// api/handlers_webhooks.cc
HttpResponse ListJobWebhooks(ServiceContext& ctx, const HttpRequest& req);

// ui/handlers_dashboard.cc: the embedded page and its assets (ui/dashboard/).
HttpResponse ServeAsset(ServiceContext& ctx, const HttpRequest& req);

// ui/handlers_plots.cc: SVG plots of a succeeded job; the state holds the rendered-plot
// cache and the one-replay-at-a-time lock.
struct PlotState;
std::shared_ptr<PlotState> MakePlotState(ServiceContext& ctx);
HttpResponse GetPlot(PlotState& plots, const HttpRequest& req);

}  // namespace ra::service
