// Route modules: each feature file adds its routes to the table. Service registers every
// module listed in RegisterAllRoutes (routes.cc); a new feature (plots, the dashboard)
// adds a module there and nothing else changes.
#pragma once

#include "service/router.h"
#include "service/service_context.h"

namespace ra::service {

void RegisterSystemRoutes(Router& router, ServiceContext& ctx);    // /healthz, /metrics
void RegisterRewardRoutes(Router& router, ServiceContext& ctx);    // /v1/validate, /v1/rewards…
void RegisterJobRoutes(Router& router, ServiceContext& ctx);       // /v1/jobs…
void RegisterArtifactRoutes(Router& router, ServiceContext& ctx);  // artifacts, models
void RegisterGateRoutes(Router& router, ServiceContext& ctx);      // /v1/jobs/{id}/verdict
void RegisterWebhookRoutes(Router& router, ServiceContext& ctx);   // /v1/jobs/{id}/webhooks

void RegisterAllRoutes(Router& router, ServiceContext& ctx);

}  // namespace ra::service
