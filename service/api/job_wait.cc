#include "service/api/job_wait.h"

#include <algorithm>
#include <chrono>
#include <optional>

#include "service/http/request_json.h"

namespace ra::service {
namespace {

using Clock = std::chrono::steady_clock;

constexpr auto kStoreRecheck = std::chrono::milliseconds(250);
constexpr auto kNearEndRecheck = std::chrono::milliseconds(20);
constexpr auto kNearEndSpan = std::chrono::seconds(2);

// When to read the store again for a job another process may finish: every 250 ms, but
// sooner once its ETA says it is about to end — half the ETA, at least 20 ms; at progress
// 1 (only the job's finishing step is left, ETA 0) that is 20 ms — so a short job's end is
// seen within tens of ms rather than up to 250 ms. The quick reads last at most 2 s per
// poll, so a stalled job with a small ETA costs a hundred reads, not 50 a second for good.
class Rechecks {
 public:
  Clock::duration Next(const JobRecord& job) {
    using Ms = std::chrono::duration<double, std::milli>;
    if (job.state != JobState::kRunning || !job.eta_s) return kStoreRecheck;
    const auto now = Clock::now();
    if (!near_end_since_) near_end_since_ = now;
    if (now - *near_end_since_ > kNearEndSpan) return kStoreRecheck;
    const Ms wait = std::clamp(Ms(*job.eta_s * 500.0), Ms(kNearEndRecheck), Ms(kStoreRecheck));
    if (wait >= Ms(kStoreRecheck)) near_end_since_.reset();
    return std::chrono::duration_cast<Clock::duration>(wait);
  }

 private:
  std::optional<Clock::time_point> near_end_since_;  // the first read that chose a quick one
};

// Counts this request as a long poll while alive; refuses when too many already wait.
class LongPollSlot {
 public:
  explicit LongPollSlot(ServiceContext& ctx) : ctx_(ctx) {
    const int limit = std::max(1, ctx.config.http.threads / 2);
    granted_ = ctx.long_polls.fetch_add(1) < limit;
  }
  ~LongPollSlot() { ctx_.long_polls.fetch_sub(1); }
  LongPollSlot(const LongPollSlot&) = delete;
  LongPollSlot& operator=(const LongPollSlot&) = delete;
  bool granted() const { return granted_; }

 private:
  ServiceContext& ctx_;
  bool granted_ = false;
};

}  // namespace

Result<WaitedJob> WaitForJob(ServiceContext& ctx, const HttpRequest& req, const std::string& id) {
  double wait_s = 0;
  if (auto w = req.Query("wait"); w && !w->empty()) {
    RA_ASSIGN_OR_RETURN(auto n, QueryInt(req, "wait", 0, 0, ctx.config.max_wait_s));
    wait_s = n;
  }
  const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(wait_s));
  std::optional<LongPollSlot> slot;
  if (wait_s > 0) slot.emplace(ctx);
  Rechecks rechecks;
  for (;;) {
    const auto seen = ctx.events.Version();  // read before the job: no lost wake-up
    RA_ASSIGN_OR_RETURN(auto job, ctx.store.GetJob(id));
    if (IsFinal(job.state) || wait_s <= 0 || !slot->granted() || Clock::now() >= deadline ||
        ctx.events.ShuttingDown()) {
      return WaitedJob{std::move(job), slot.has_value() && !slot->granted()};
    }
    // Events are bumped by this server's own workers only; a worker in another process
    // that shares the store (`rewardaudit worker` on another host, against PostgreSQL)
    // finishes jobs without telling us, so look at the store again every so often.
    ctx.events.WaitChange(seen, std::min(deadline, Clock::now() + rechecks.Next(job)));
  }
}

void MarkRefused(HttpResponse& response, const WaitedJob& waited) {
  if (waited.refused) response.SetHeader("X-Wait-Refused", "too many long polls");
}

}  // namespace ra::service
