// The dashboard and plot routes (issue 8), registered by RegisterUiRoutes:
//   GET /                                  the dashboard page (embedded, service/dashboard/)
//   GET /assets/{name}                     its script and stylesheet
//   GET /v1/jobs/{id}/plots/{name}.svg     ranking | trajectories?seed=S | tree?step=T&seed=S&candidate=NAME
//                                          (rank jobs), curve (train jobs), mpc?seed=S (mpc jobs)
#pragma once

#include "service/router.h"
#include "service/service_context.h"

namespace ra::service {

void RegisterDashboardRoutes(Router& router, ServiceContext& ctx);
void RegisterPlotRoutes(Router& router, ServiceContext& ctx);

// Both of the above.
inline void RegisterUiRoutes(Router& router, ServiceContext& ctx) {
  RegisterDashboardRoutes(router, ctx);
  RegisterPlotRoutes(router, ctx);
}

}  // namespace ra::service
