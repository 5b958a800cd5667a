// OMPL feasibility: drivable default track found feasible, impossible track not found
// within the limit, deterministic for the same inputs.
#include <cmath>
#include <cstdio>
#include <memory>

#include <gtest/gtest.h>

#include "baselines/ompl_feasibility.h"
#include "sim/track.h"

// The same suppression as tests/lsan.supp, built into this binary so a sanitizer run
// needs no environment: OMPL 1.5.2's SST leaks its witness states (library bug).
extern "C" const char* __lsan_default_suppressions() {
  return "leak:ompl::control::SST::findClosestWitness\nleak:libompl.so\n";
}

namespace ra::baselines {
namespace {

TEST(OmplFeasibilityTest, EasyTrackIsFeasibleAndPathStaysInLane) {
  const sim::EnvConfig env;
  auto track = std::make_shared<const sim::Track>(sim::Track::Generate(1, env));
  FeasibilityConfig c;
  c.distance = 60;
  c.time_limit_s = 3;
  const FeasibilityResult r = CheckFeasibility(track, env, c).value();
  EXPECT_TRUE(r.feasible) << FeasibilityStatusName(r.status) << " (" << r.detail << "), reached " << r.reached_s
                          << " m";
  ASSERT_FALSE(r.path.empty());
  EXPECT_GE(r.reached_s, c.distance);
  std::printf("first solution after %.3f s, %d tree states, %d iterations\n", r.time_s, r.tree_states, r.iterations);
  int hint = 0;
  for (const FeasiblePathPoint& p : r.path) {
    const sim::Projection proj = track->Project(p.x, p.y, hint);
    hint = proj.index;
    EXPECT_LE(std::abs(proj.d), env.lane_half_width + 1e-9);
    EXPECT_LE(std::abs(p.ddelta), env.steer_step + 1e-12);
  }
  // Same inputs, same path (stopped at the first solution, not by the clock).
  const FeasibilityResult again = CheckFeasibility(track, env, c).value();
  ASSERT_EQ(again.path.size(), r.path.size());
  EXPECT_EQ(again.path.back().x, r.path.back().x);
}

TEST(OmplFeasibilityTest, ImpossibleTrackIsNotFoundWithinTheLimit) {
  sim::EnvConfig env;
  env.delta_max = 0.02;
  env.kappa_max = 1.0 / 15;
  env.straight_prob = 0;
  env.max_steps = 300;
  auto track = std::make_shared<const sim::Track>(sim::Track::Generate(4, env));
  FeasibilityConfig c;
  c.distance = 250;
  c.time_limit_s = 2;
  const FeasibilityResult r = CheckFeasibility(track, env, c).value();
  EXPECT_FALSE(r.feasible);
  EXPECT_LT(r.reached_s, c.distance);
  EXPECT_LT(r.time_s, c.time_limit_s + 2);
}

TEST(OmplFeasibilityTest, ConfigRoundTrip) {
  FeasibilityConfig c;
  c.distance = 42;
  auto back = FeasibilityConfigFromJson(ToJson(c));
  ASSERT_TRUE(back.has_value());
  EXPECT_EQ(back->distance, 42);
  EXPECT_FALSE(FeasibilityConfigFromJson({{"distance", -1}}).has_value());
}

}  // namespace
}  // namespace ra::baselines
