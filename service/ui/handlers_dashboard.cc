// GET / and GET /assets/{name}: the embedded dashboard (service/ui/dashboard/).
#include "service/http/api_error.h"
#include "service/ui/dashboard/dashboard.h"
#include "service/handlers.h"

namespace ra::service {

HttpResponse ServeAsset(ServiceContext&, const HttpRequest& req) {
  const auto asset = dashboard::DashboardAsset(req.path);
  if (!asset) return ErrorResponse(404, "not_found", "no such dashboard file");
  HttpResponse r;
  // Revalidated on every load (cheap: 304), so a new binary's page is never stale.
  r.SetHeader("Cache-Control", "no-cache");
  r.SetHeader("ETag", std::string(asset->etag));
  r.SetHeader("X-Content-Type-Options", "nosniff");
  r.SetHeader("Content-Security-Policy", std::string(dashboard::kDashboardCsp));
  r.SetHeader("Referrer-Policy", "no-referrer");
  if (auto inm = req.Header("if-none-match"); inm && *inm == asset->etag) {
    r.status = 304;
    r.content_type = "";
    return r;
  }
  r.content_type = std::string(asset->content_type);
  r.body = std::string(asset->body);
  return r;
}

}  // namespace ra::service
