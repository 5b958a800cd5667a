// The long poll's re-read schedule (service/api/long_poll_rechecks.h): 250 ms by default,
// sooner near a running job's end, never quick for more than 2 s.
#include "service/api/long_poll_rechecks.h"

#include <chrono>

#include <gtest/gtest.h>

namespace ra::service {
namespace {

using std::chrono::milliseconds;
using Clock = LongPollRechecks::Clock;

JobRecord Running(std::optional<double> eta_s) {
  JobRecord job;
  job.state = JobState::kRunning;
  job.eta_s = eta_s;
  return job;
}

TEST(LongPollRechecks, DefaultWithoutAnEtaOrWhenNotRunning) {
  LongPollRechecks r;
  const auto t = Clock::now();
  EXPECT_EQ(r.Next(Running(std::nullopt), t), LongPollRechecks::kDefault);
  JobRecord queued;
  queued.eta_s = 0.0;
  EXPECT_EQ(r.Next(queued, t), LongPollRechecks::kDefault);
  EXPECT_EQ(r.Next(Running(30.0), t), LongPollRechecks::kDefault);
}

TEST(LongPollRechecks, HalfTheEtaNearTheEndAndTwentyMsAtTheFinishingStep) {
  LongPollRechecks r;
  const auto t = Clock::now();
  EXPECT_EQ(r.Next(Running(0.2), t), std::chrono::duration_cast<Clock::duration>(milliseconds(100)));
  EXPECT_EQ(r.Next(Running(0.0), t + milliseconds(100)), LongPollRechecks::kNearEnd);
}

TEST(LongPollRechecks, QuickReadsStopTwoSecondsAfterTheFirst) {
  LongPollRechecks r;
  const auto t = Clock::now();
  EXPECT_EQ(r.Next(Running(0.0), t), LongPollRechecks::kNearEnd);
  EXPECT_EQ(r.Next(Running(0.0), t + milliseconds(1900)), LongPollRechecks::kNearEnd);
  EXPECT_EQ(r.Next(Running(0.0), t + milliseconds(2100)), LongPollRechecks::kDefault);
  // A job whose ETA grew again (more work than estimated) may be quick once more later.
  EXPECT_EQ(r.Next(Running(10.0), t + milliseconds(2300)), LongPollRechecks::kDefault);
  EXPECT_EQ(r.Next(Running(0.0), t + milliseconds(2500)), LongPollRechecks::kNearEnd);
}

}  // namespace
}  // namespace ra::service
