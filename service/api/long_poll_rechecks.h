// How often a long poll (job_wait.h) reads a job from the store again. Events reach the
// server from its own workers only; a worker in another process that shares the store
// (`rewardaudit worker` against PostgreSQL) finishes jobs without telling it, so the
// poll looks again: every 250 ms, but sooner once the job's ETA says it is about to
// end — half the ETA, at least 20 ms; at progress 1 (the engine is done, the job's
// finishing step runs, ETA 0) that is every 20 ms — so a short job's end is seen tens of
// ms after it rather than up to 250 ms (docs/scale-out.md, "Short jobs"). The quick reads
// last at most 2 s per poll, so a stalled job with a small ETA costs about a hundred
// reads, not 50 a second for as long as it stalls.
#pragma once

#include <algorithm>
#include <chrono>
#include <optional>

#include "service/store/records.h"

namespace ra::service {

class LongPollRechecks {
 public:
  using Clock = std::chrono::steady_clock;
  static constexpr auto kDefault = std::chrono::milliseconds(250);
  static constexpr auto kNearEnd = std::chrono::milliseconds(20);
  static constexpr auto kNearEndSpan = std::chrono::seconds(2);

  // The wait before the next read, for `job` as just read at `now`.
  Clock::duration Next(const JobRecord& job, Clock::time_point now) {
    using Ms = std::chrono::duration<double, std::milli>;
    if (job.state != JobState::kRunning || !job.eta_s) {
      near_end_since_.reset();
      return kDefault;
    }
    const Ms wait = std::clamp(Ms(*job.eta_s * 500.0), Ms(kNearEnd), Ms(kDefault));
    if (wait >= Ms(kDefault)) {
      near_end_since_.reset();
      return kDefault;
    }
    if (!near_end_since_) near_end_since_ = now;
    if (now - *near_end_since_ > kNearEndSpan) return kDefault;
    return std::chrono::duration_cast<Clock::duration>(wait);
  }

 private:
  std::optional<Clock::time_point> near_end_since_;  // the first read that chose a quick one
};

}  // namespace ra::service
