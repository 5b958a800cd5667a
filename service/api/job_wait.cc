#include "service/api/job_wait.h"

#include <algorithm>
#include <chrono>
#include <optional>

#include "service/api/long_poll_rechecks.h"
#include "service/http/request_json.h"

namespace ra::service {
namespace {

using Clock = std::chrono::steady_clock;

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
  LongPollRechecks rechecks;
  for (;;) {
    const auto seen = ctx.events.Version();  // read before the job: no lost wake-up
    RA_ASSIGN_OR_RETURN(auto job, ctx.store.GetJob(id));
    if (IsFinal(job.state) || wait_s <= 0 || !slot->granted() || Clock::now() >= deadline ||
        ctx.events.ShuttingDown()) {
      return WaitedJob{std::move(job), slot.has_value() && !slot->granted()};
    }
    // Events come from this server's own workers only: look at the store again too.
    const auto now = Clock::now();
    ctx.events.WaitChange(seen, std::min(deadline, now + rechecks.Next(job, now)));
  }
}

void MarkRefused(HttpResponse& response, const WaitedJob& waited) {
  if (waited.refused) response.SetHeader("X-Wait-Refused", "too many long polls");
}

}  // namespace ra::service
