#include "service/routes_ui.h"
#include "service/handlers.h"

namespace ra::service {

void RegisterAllRoutes(Router& router, ServiceContext& ctx) {
  RegisterSystemRoutes(router, ctx);
  RegisterRewardRoutes(router, ctx);
  RegisterJobRoutes(router, ctx);
  RegisterArtifactRoutes(router, ctx);
  RegisterGateRoutes(router, ctx);
  RegisterWebhookRoutes(router, ctx);
  RegisterUiRoutes(router, ctx);
}

}  // namespace ra::service
