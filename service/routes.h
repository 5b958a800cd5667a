// Fills the router with the service's routes (the table is routes.cc).
#pragma once

#include "service/http/router.h"
#include "service/service_context.h"

namespace ra::service {

void RegisterAllRoutes(Router& router, ServiceContext& ctx);

}  // namespace ra::service
