#include "service/worker/progress_reporter.h"

#include <algorithm>
#include <optional>

namespace ra::service {

void ProgressReporter::Report(double fraction) {
  std::unique_lock lock(mu_, std::try_to_lock);
  if (!lock.owns_lock()) return;  // another thread is writing; this report is not needed
  best_ = std::max(best_, std::clamp(fraction, 0.0, 1.0));
  const auto now = std::chrono::steady_clock::now();
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  std::optional<double> eta;
  if (best_ >= 0.01) eta = elapsed * (1.0 - best_) / best_;
  // Near the end, also when the ETA has halved since the last write: a long poll in
  // another process re-reads after half the stored ETA, so a stale one (up to an interval
  // old) made it see a short job's end up to half an interval late.
  const bool halved = eta && written_eta_ && *eta < interval_.count() && *eta <= 0.5 * *written_eta_;
  if (now - last_write_ < interval_ && best_ < 1.0 && !halved) return;
  last_write_ = now;
  written_eta_ = eta;
  auto cancel = store_.UpdateProgress(job_id_, best_, eta);
  if (cancel && *cancel) cancel_.store(true);
  events_.Notify();
}

}  // namespace ra::service
