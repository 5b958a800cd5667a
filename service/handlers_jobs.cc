// POST /v1/jobs, GET /v1/jobs, GET /v1/jobs/{id} (?wait= long poll),
// POST /v1/jobs/{id}/cancel.
#include <algorithm>
#include <chrono>
#include <cmath>

#include <spdlog/spdlog.h>

#include "service/api_error.h"
#include "service/handlers.h"
#include "service/job_request.h"
#include "service/job_view.h"
#include "service/request_json.h"
#include "service/store/ids.h"

namespace ra::service {
namespace {

using Clock = std::chrono::steady_clock;

// Seconds a client should wait before retrying a full queue: the queue drained at one
// job per worker per typical job duration, bounded to [1, 60].
int RetryAfterSeconds(const ServiceContext& ctx) {
  return std::clamp(2 * ctx.config.max_queue / std::max(1, ctx.config.workers), 1, 60);
}

HttpResponse SubmitJob(ServiceContext& ctx, const HttpRequest& req) {
  if (ctx.shutting_down.load()) {
    return ErrorResponse(503, "shutting_down", "the server is shutting down; retry on its successor");
  }
  auto body = ParseJsonBody(req);
  if (!body) return ErrorResponse(body.error());
  auto prepared = PrepareJob(*body, ctx.store, ctx.kinds, ctx.config.limits);
  if (!prepared) return ErrorResponse(prepared.error());
  if (!prepared->force) {
    auto hit = ctx.store.FindSucceeded(prepared->config.at("kind").get<std::string>(), prepared->config_hash,
                                       prepared->config_text);
    if (!hit) return ErrorResponse(hit.error());
    if (hit->has_value()) return RawJsonResponse(200, JobJson(**hit, {.cached = true}));
  }
  NewJob job{NewId("job"), prepared->config.at("kind").get<std::string>(), prepared->config_text,
             prepared->config_hash, prepared->reward_ids};
  auto inserted = ctx.store.InsertJob(job, ctx.config.max_queue);
  if (!inserted) {
    HttpResponse r = ErrorResponse(inserted.error());
    if (r.status == 429) r.SetHeader("Retry-After", std::to_string(RetryAfterSeconds(ctx)));
    return r;
  }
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

// Counts this request as a long poll while alive; refuses when too many already wait
// (each one holds an HTTP thread), in which case the poll answers at once.
class LongPollSlot {
 public:
  explicit LongPollSlot(ServiceContext& ctx) : ctx_(ctx) {
    const int limit = std::max(1, ctx.config.http.threads / 2);
    granted_ = ctx.long_polls.fetch_add(1) < limit;
  }
  ~LongPollSlot() { ctx_.long_polls.fetch_sub(1); }
  bool granted() const { return granted_; }

 private:
  ServiceContext& ctx_;
  bool granted_ = false;
};

HttpResponse GetJob(ServiceContext& ctx, const HttpRequest& req) {
  const std::string id(req.Param("id"));
  double wait_s = 0;
  if (auto w = req.Query("wait"); w && !w->empty()) {
    auto n = QueryInt(req, "wait", 0, 0, ctx.config.max_wait_s);
    if (!n) return ErrorResponse(n.error());
    wait_s = *n;
  }
  const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(wait_s));
  std::optional<LongPollSlot> slot;
  if (wait_s > 0) slot.emplace(ctx);
  for (;;) {
    const auto seen = ctx.events.Version();  // read before the job: no lost wake-up
    auto job = ctx.store.GetJob(id);
    if (!job) return ErrorResponse(job.error());
    if (IsFinal(job->state) || wait_s <= 0 || !slot->granted() || Clock::now() >= deadline ||
        ctx.events.ShuttingDown()) {
      HttpResponse r = RawJsonResponse(200, JobJson(*job));
      if (slot && !slot->granted()) r.SetHeader("X-Wait-Refused", "too many long polls");
      return r;
    }
    ctx.events.WaitChange(seen, deadline);
  }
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

}  // namespace

void RegisterJobRoutes(Router& router, ServiceContext& ctx) {
  router.Add("POST", "/v1/jobs", [&ctx](const HttpRequest& r) { return SubmitJob(ctx, r); }, {.mutating = true});
  router.Add("GET", "/v1/jobs", [&ctx](const HttpRequest& r) { return ListJobs(ctx, r); });
  router.Add("GET", "/v1/jobs/{id}", [&ctx](const HttpRequest& r) { return GetJob(ctx, r); });
  router.Add("POST", "/v1/jobs/{id}/cancel", [&ctx](const HttpRequest& r) { return CancelJob(ctx, r); },
             {.mutating = true});
}

}  // namespace ra::service
