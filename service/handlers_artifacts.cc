// GET /v1/jobs/{id}/artifacts, GET /v1/artifacts/{id}, POST /v1/models/{id}/act.
#include "service/api_error.h"
#include "service/handlers.h"
#include "service/model_cache.h"
#include "service/request_json.h"

namespace ra::service {
namespace {

HttpResponse ListArtifacts(ServiceContext& ctx, const HttpRequest& req) {
  const std::string id(req.Param("id"));
  if (auto job = ctx.store.GetJob(id); !job) return ErrorResponse(job.error());
  auto list = ctx.store.ListArtifacts(id);
  if (!list) return ErrorResponse(list.error());
  nlohmann::json items = nlohmann::json::array();
  for (const auto& a : *list) {
    items.push_back({{"id", a.id},
                     {"name", a.name},
                     {"kind", a.kind},
                     {"content_type", a.content_type},
                     {"size", a.size},
                     {"created_at", a.created_at},
                     {"href", "/v1/artifacts/" + a.id}});
  }
  return JsonResponse(200, {{"job_id", id}, {"artifacts", items}});
}

// Streamed from the store a chunk at a time (a model or replay can be up to the 256 MiB
// artifact cap; reading it whole per request would let a few downloads exhaust memory).
HttpResponse ServeArtifact(Store& store, Result<ArtifactRecord> a) {
  if (!a) return ErrorResponse(a.error());
  HttpResponse r;
  r.content_type = a->content_type;
  r.SetHeader("Content-Disposition", "inline; filename=\"" + a->name + "\"");
  r.SetHeader("Cache-Control", "public, max-age=31536000, immutable");  // artifacts never change
  r.stream_size = a->size;
  r.stream = [&store, id = a->id](std::int64_t offset, std::int64_t length) {
    return store.ReadArtifactRange(id, offset, length);
  };
  return r;
}

HttpResponse GetArtifact(ServiceContext& ctx, const HttpRequest& req) {
  return ServeArtifact(ctx.store, ctx.store.GetArtifactInfo(req.Param("id")));
}

// By file name within a job: /v1/jobs/{id}/artifacts/ranking.csv.
HttpResponse GetJobArtifact(ServiceContext& ctx, const HttpRequest& req) {
  const std::string id(req.Param("id"));
  if (auto job = ctx.store.GetJob(id); !job) return ErrorResponse(job.error());
  auto list = ctx.store.ListArtifacts(id);
  if (!list) return ErrorResponse(list.error());
  for (const auto& a : *list) {
    if (a.name == req.Param("name")) return ServeArtifact(ctx.store, a);
  }
  return ErrorResponse(404, "not_found", "job '" + id + "' has no artifact named '" + std::string(req.Param("name")) + "'");
}

}  // namespace

void RegisterArtifactRoutes(Router& router, ServiceContext& ctx) {
  router.Add("GET", "/v1/jobs/{id}/artifacts", [&ctx](const HttpRequest& r) { return ListArtifacts(ctx, r); });
  router.Add("GET", "/v1/jobs/{id}/artifacts/{name}", [&ctx](const HttpRequest& r) { return GetJobArtifact(ctx, r); });
  router.Add("GET", "/v1/artifacts/{id}", [&ctx](const HttpRequest& r) { return GetArtifact(ctx, r); });
  auto models = std::make_shared<ModelCache>(ctx.store);
  router.Add("POST", "/v1/models/{id}/act", [models](const HttpRequest& r) {
    auto body = ParseJsonBody(r);
    if (!body) return ErrorResponse(body.error());
    auto out = models->Act(r.Param("id"), *body);
    if (!out) return ErrorResponse(out.error());
    return JsonResponse(200, *out);
  });
}

}  // namespace ra::service
