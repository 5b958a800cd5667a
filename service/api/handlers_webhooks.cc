// GET /v1/jobs/{id}/webhooks: the job's webhook deliveries and what became of them
// (state, attempts, last status), as recorded by the dispatcher.
#include "service/http/api_error.h"
#include "service/handlers.h"

namespace ra::service {
namespace {

nlohmann::json OrNull(const std::string& s) { return s.empty() ? nlohmann::json() : nlohmann::json(s); }

}  // namespace

HttpResponse ListJobWebhooks(ServiceContext& ctx, const HttpRequest& req) {
  const std::string id(req.Param("id"));
  if (auto job = ctx.store.GetJob(id); !job) return ErrorResponse(job.error());
  auto hooks = ctx.store.ListWebhooks(id);
  if (!hooks) return ErrorResponse(hooks.error());
  nlohmann::json list = nlohmann::json::array();
  for (const WebhookRecord& w : *hooks) {
    list.push_back({{"id", w.id},
                    {"url", w.url},
                    {"state", w.state},
                    {"attempts", w.attempts},
                    {"last_status", w.last_status == 0 ? nlohmann::json() : nlohmann::json(w.last_status)},
                    {"last_error", OrNull(w.last_error)},
                    {"created_at", w.created_at},
                    {"updated_at", w.updated_at},
                    {"delivered_at", OrNull(w.delivered_at)}});
  }
  return JsonResponse(200, {{"job_id", id}, {"webhooks", std::move(list)}});
}

}  // namespace ra::service
