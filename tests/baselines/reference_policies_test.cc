// The reference policies on the simulator: pure pursuit keeps the lane, hold does not;
// and the simulator's determinism, clone and trace checked by driving it with pure pursuit
// (here, not in tests/sim: the simulator's tests do not reach up to baselines/).
#include "baselines/reference_policies.h"

#include <algorithm>
#include <cstdint>
#include <string>

#include <gtest/gtest.h>

#include "sim/episode.h"
#include "sim/lane_env.h"

namespace ra::sim {
namespace {

TEST(LaneEnv, SameSeedSameTrajectoryCloneBranchesIndependently) {
  EnvConfig c;
  LaneEnv a = LaneEnv::ForSeed(5, c), b = LaneEnv::ForSeed(5, c);
  baselines::PurePursuitPolicy pp;
  for (int i = 0; i < 200; ++i) {
    const int action = pp.Act(a);
    a.Step(action);
    b.Step(action);
    ASSERT_EQ(a.state().x, b.state().x);
    ASSERT_EQ(a.state().y, b.state().y);
  }
  LaneEnv branch = a.Clone();
  branch.Step(0);
  branch.Step(0);
  EXPECT_NE(branch.state().x, a.state().x);
  const EnvState saved = a.state();
  a.Step(2);
  a.Restore(saved);
  EXPECT_EQ(a.state().x, saved.x);
  LaneEnv other = LaneEnv::ForSeed(6, c);
  EXPECT_NE(other.Reset()[1], LaneEnv::ForSeed(5, c).Reset()[1]);
}

TEST(ReferencePolicies, PurePursuitKeepsTheLaneOnAtLeast95Of100Seeds) {
  EnvConfig c;
  int kept = 0;
  baselines::PurePursuitPolicy pp;
  for (std::uint64_t seed = 0; seed < 100; ++seed) {
    LaneEnv env = LaneEnv::ForSeed(seed, c);
    const EpisodeResult r = RunEpisode(env, pp);
    if (!r.off_track && r.steps == c.max_steps) ++kept;
  }
  EXPECT_GE(kept, 95);
}

TEST(ReferencePolicies, HoldLeavesTheLaneOnCurvyTracks) {
  EnvConfig c;
  baselines::HoldPolicy hold;
  double total = 0;
  for (std::uint64_t seed = 0; seed < 20; ++seed) {
    LaneEnv env = LaneEnv::ForSeed(seed, c);
    total += RunEpisode(env, hold).steps;
  }
  EXPECT_LT(total / 20, 200);
}

TEST(Episode, TraceRecordsEveryStep) {
  EnvConfig c;
  c.max_steps = 50;
  LaneEnv env = LaneEnv::ForSeed(2, c);
  baselines::PurePursuitPolicy pp;
  const EpisodeResult r = RunEpisode(env, pp, {.record_trace = true});
  ASSERT_EQ(r.trace.size(), 50u);
  EXPECT_EQ(r.trace.back().t, 50);
  EXPECT_EQ(r.steps, 50);
  const std::string csv = TraceToCsv(r.trace);
  EXPECT_EQ(csv.rfind("t,x,y,s,d,psi,delta,action,reward\n", 0), 0u);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 51);
}

}  // namespace
}  // namespace ra::sim
