// DELETE /v1/jobs/{id}, POST and DELETE /v1/jobs/{id}/pin (docs/operations.md,
// "Retention"). A deleted job's model stops answering /v1/models/{id}/act at once:
// ModelCache checks its artifact is still stored.
#include <spdlog/spdlog.h>

#include "service/handlers.h"
#include "service/http/api_error.h"
#include "service/wire/job_view.h"

namespace ra::service {
namespace {

HttpResponse SetPin(ServiceContext& ctx, const HttpRequest& req, bool pinned) {
  auto job = ctx.store.SetPinned(req.Param("id"), pinned);
  if (!job) return ErrorResponse(job.error());
  ctx.events.Notify();
  return RawJsonResponse(200, JobJson(*job, {.config = false, .result = false}));
}

}  // namespace

HttpResponse DeleteJob(ServiceContext& ctx, const HttpRequest& req) {
  const std::string id(req.Param("id"));
  if (auto s = ctx.store.DeleteJob(id); !s) return ErrorResponse(s.error());
  ctx.events.Notify();
  // The freed pages leave a SQLite file now (a job's pages: milliseconds), not at a GC
  // pass that may never be configured; the job is gone either way.
  if (auto s = ctx.store.ReclaimSpace(false); !s) {
    spdlog::warn("event=reclaim_failed job={} error=\"{}\"", id, s.error().message);
  }
  spdlog::info("event=job_deleted job={} request_id={}", id, req.request_id);
  return JsonResponse(200, {{"id", id}, {"deleted", true}});
}

HttpResponse PinJob(ServiceContext& ctx, const HttpRequest& req) { return SetPin(ctx, req, true); }
HttpResponse UnpinJob(ServiceContext& ctx, const HttpRequest& req) { return SetPin(ctx, req, false); }

}  // namespace ra::service
