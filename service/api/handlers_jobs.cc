// POST /v1/jobs, GET /v1/jobs, GET /v1/jobs/{id} (?wait= long poll),
// POST /v1/jobs/{id}/cancel.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>

#include <spdlog/spdlog.h>

#include "service/http/api_error.h"
#include "service/handlers.h"
#include "service/jobs/job_request.h"
#include "service/wire/job_view.h"
#include "service/api/job_wait.h"
#include "service/webhooks/webhook_url.h"
#include "service/http/request_json.h"
#include "service/store/ids.h"

namespace ra::service {
namespace {

using Clock = std::chrono::steady_clock;

// Seconds a client should wait before retrying a full queue: the queue drained at one
// job per worker per typical job duration, bounded to [1, 60].
int RetryAfterSeconds(const ServiceContext& ctx) {
  return std::clamp(2 * ctx.config.max_queue / std::max(1, ctx.config.workers), 1, 60);
}

// A failure here leaves the job without its webhook; the job itself is queued, so the
// submission still answers with it (the log says what was lost).
void AddWebhook(ServiceContext& ctx, const std::string& job_id, const std::string& url) {
  if (auto w = ctx.store.InsertWebhook(job_id, url); !w) {
    spdlog::error("event=webhook_insert_failed job={} error=\"{}\"", job_id, w.error().message);
  }
  ctx.events.Notify();
}

}  // namespace

HttpResponse SubmitJob(ServiceContext& ctx, const HttpRequest& req) {
  if (ctx.shutting_down.load()) {
    return ErrorResponse(503, "shutting_down", "the server is shutting down; retry on its successor");
  }
  auto body = ParseJsonBody(req);
  if (!body) return ErrorResponse(body.error());
  // `notify` is about delivery, not the computation: kept out of the config (and its
  // cache key) and checked against the allowlist before anything is queued.
  std::optional<std::string> notify;
  if (body->is_object() && body->contains("notify")) {
    auto url = ReadNotify((*body)["notify"], ctx.config.webhooks.allow);
    if (!url) return ErrorResponse(url.error());
    notify = std::move(*url);
    body->erase("notify");
  }
  auto prepared = PrepareJob(*body, ctx.store, ctx.kinds, ctx.config.limits);
  if (!prepared) return ErrorResponse(prepared.error());
  if (!prepared->force) {
    auto hit = ctx.store.FindSucceeded(prepared->config.at("kind").get<std::string>(), prepared->config_hash,
                                       prepared->config_text);
    if (!hit) return ErrorResponse(hit.error());
    if (hit->has_value()) {
      if (notify) AddWebhook(ctx, (*hit)->id, *notify);  // already final: notified at once
      return RawJsonResponse(200, JobJson(**hit, {.cached = true}));
    }
  }
  NewJob job{NewId("job"), prepared->config.at("kind").get<std::string>(), prepared->config_text,
             prepared->config_hash, prepared->reward_ids, prepared->config.value("from_job", "")};
  auto inserted = ctx.store.InsertJob(job, ctx.config.max_queue);
  if (!inserted) {
    HttpResponse r = ErrorResponse(inserted.error());
    if (r.status == 429) r.SetHeader("Retry-After", std::to_string(RetryAfterSeconds(ctx)));
    return r;
  }
  if (notify) AddWebhook(ctx, inserted->id, *notify);
  ctx.workers.Notify();
  ctx.events.Notify();
  spdlog::info("event=job_queued job={} kind={} request_id={}", inserted->id, inserted->kind, req.request_id);
  HttpResponse r = RawJsonResponse(202, JobJson(*inserted));
  r.SetHeader("Location", "/v1/jobs/" + inserted->id);
  return r;
}

HttpResponse ListJobs(ServiceContext& ctx, const HttpRequest& req) {
  JobFilter f;
  if (auto s = req.Query("state"); s && !s->empty()) {
    f.state = ParseJobState(*s);
    if (!f.state) {
      return ErrorResponse(Error{ErrorKind::kParse, "invalid_query",
                                 "state: expected queued, running, succeeded, failed or cancelled", {}, "state"});
    }
  }
  if (auto k = req.Query("kind"); k) f.kind = std::string(*k);
  auto limit = QueryInt(req, "limit", 50, 1, 200);
  if (!limit) return ErrorResponse(limit.error());
  f.limit = *limit;
  if (auto t = req.Query("page_token"); t && !t->empty()) {
    auto seq = DecodePageToken(*t);
    if (!seq) return ErrorResponse(seq.error());
    f.before_seq = *seq;
  }
  auto page = ctx.store.ListJobs(f);
  if (!page) return ErrorResponse(page.error());
  std::string out = "{\"jobs\":[";
  for (std::size_t i = 0; i < page->jobs.size(); ++i) {
    if (i) out += ',';
    out += JobJson(page->jobs[i], {.config = false, .result = false});
  }
  out += "],\"next_page_token\":";
  out += page->next_before_seq ? "\"" + EncodePageToken(page->next_before_seq) + "\"" : "null";
  out += '}';
  return RawJsonResponse(200, std::move(out));
}

HttpResponse GetJob(ServiceContext& ctx, const HttpRequest& req) {
  auto waited = WaitForJob(ctx, req, std::string(req.Param("id")));
  if (!waited) return ErrorResponse(waited.error());
  HttpResponse r = RawJsonResponse(200, JobJson(waited->job));
  MarkRefused(r, *waited);
  return r;
}

HttpResponse CancelJob(ServiceContext& ctx, const HttpRequest& req) {
  const std::string id(req.Param("id"));
  auto outcome = ctx.store.CancelJob(id);
  if (!outcome) return ErrorResponse(outcome.error());
  if (*outcome == CancelOutcome::kRequested) {
    ctx.workers.CancelRunning(id);
    // The engine checks its flag often; answer with the final state when it comes
    // within two seconds (a job in another process learns it at its next progress write).
    const auto deadline = Clock::now() + std::chrono::seconds(2);
    for (;;) {
      const auto seen = ctx.events.Version();
      auto job = ctx.store.GetJob(id);
      if (!job) return ErrorResponse(job.error());
      if (IsFinal(job->state) || Clock::now() >= deadline || ctx.events.ShuttingDown()) {
        return RawJsonResponse(200, JobJson(*job));
      }
      ctx.events.WaitChange(seen, deadline);
    }
  }
  ctx.events.Notify();
  auto job = ctx.store.GetJob(id);
  if (!job) return ErrorResponse(job.error());
  return RawJsonResponse(200, JobJson(*job));
}

}  // namespace ra::service
