#include "sim/lane_env.h"

#include <array>
#include <cmath>
#include <cstring>
#include <numbers>

#include <gtest/gtest.h>

#include "common/rng.h"
#include "reward/compiled_reward.h"
#include "sim/angles.h"
#include "sim/fast_atan2.h"
#include "sim/episode.h"
#include "sim/pure_pursuit.h"
#include "test_tracks.h"

namespace ra::sim {
namespace {

using testing::StraightTrack;

// The planner's Transit (the transition now, the reward later from the recorded inputs)
// must drive exactly like Advance, and give exactly Advance's reward, over a long random
// episode: the steering-angle cache and the batch evaluation change no number.
TEST(LaneEnv, TransitThenEvaluateEqualsAdvanceBitForBit) {
  auto r = reward::Compile("off_track ? -10 : (vx * cos(psi) - abs(d)) * 0.1 + look2 * 0.01");
  ASSERT_TRUE(r);
  auto reward = std::make_shared<const reward::CompiledReward>(std::move(*r));
  EnvConfig c;
  c.lane_half_width = 1e6;  // a long episode
  LaneEnv a = LaneEnv::ForSeed(5, c, reward), b = LaneEnv::ForSeed(5, c, reward);
  Rng rng(9);
  for (int t = 0; t < 900 && !a.done(); ++t) {
    const int action = static_cast<int>(rng.Below(kNumActions));
    const StepOutcome oa = a.Advance(action);
    reward::StepVars vars;
    const StepOutcome ob = b.Transit(action, &vars);
    double rb = 0;
    reward->EvaluateBatch(&vars, 1, &rb);
    ASSERT_EQ(std::memcmp(&oa.reward, &rb, sizeof rb), 0) << t;
    ASSERT_EQ(oa.terminated, ob.terminated);
    ASSERT_EQ(a.state().x, b.state().x) << t;
    ASSERT_EQ(a.state().theta, b.state().theta) << t;
    ASSERT_EQ(a.state().d, b.state().d) << t;
  }
  // A restored state steps exactly as it did the first time (the cache holds every δ).
  LaneEnv fresh = LaneEnv::ForSeed(5, c, reward);
  const EnvState mid = a.state();
  const StepOutcome again = a.Advance(0);
  fresh.Restore(mid);
  const StepOutcome once = fresh.Advance(0);
  EXPECT_EQ(again.reward, once.reward);
  EXPECT_EQ(a.state().x, fresh.state().x);
}

// The planner's random rollout (one function on a local state and generator) must be
// Transit in a loop with the same draws: the same actions, reward inputs, end state and
// generator state, bit for bit, whether or not the reward reads the lookahead (which
// takes the looped path), and stopping where the episode ends.
TEST(LaneEnv, TransitRandomEqualsTransitInALoop) {
  for (const char* text : {"off_track ? -10 : (vx * cos(psi) - abs(d)) * 0.1 + kappa + progress + t",
                           "look3 - abs(d)"}) {
    auto r = reward::Compile(text);
    ASSERT_TRUE(r) << text;
    auto reward = std::make_shared<const reward::CompiledReward>(std::move(*r));
    EnvConfig c;
    for (std::uint64_t seed : {2u, 7u}) {
      LaneEnv a = LaneEnv::ForSeed(seed, c, reward), b = LaneEnv::ForSeed(seed, c, reward);
      Rng ra(seed + 11), rb(seed + 11);
      int rollouts = 0, ended = 0;
      while (!a.done() && rollouts < 400) {
        const EnvState from = a.state();
        std::array<reward::StepVars, 30> va{}, vb{};
        std::array<int, 30> acts{};
        const int n = a.TransitRandom(ra, 30, va.data(), acts.data());
        b.Restore(from);
        int m = 0;
        for (; m < 30 && !b.done(); ++m) {
          const int action = static_cast<int>(rb.Below(kNumActions));
          ASSERT_EQ(acts[static_cast<std::size_t>(m)], action) << text << " step " << m;
          b.Transit(action, &vb[static_cast<std::size_t>(m)]);
          for (reward::VarMask bit = 0; bit < static_cast<reward::VarMask>(reward::kNumVars); ++bit) {
            if (!(reward->UsedVariables() & (reward::VarMask{1} << bit))) continue;
            ASSERT_EQ(va[static_cast<std::size_t>(m)].values[bit], vb[static_cast<std::size_t>(m)].values[bit])
                << text << " step " << m << " var " << reward::kVarNames[bit];
          }
        }
        ASSERT_EQ(n, m) << text;
        ASSERT_EQ(a.state().x, b.state().x);
        ASSERT_EQ(a.state().d, b.state().d);
        ASSERT_EQ(a.state().proj_index, b.state().proj_index);
        ASSERT_EQ(a.done(), b.done());
        ended += a.done() ? 1 : 0;
        // Carry on from the rollout's start with one pure-pursuit step (it keeps the
        // lane), so the next rollout starts further along the track.
        a.Restore(from);
        a.Advance(PurePursuitAction(a));
        ++rollouts;
      }
      EXPECT_EQ(ra.NextU64(), rb.NextU64());
      EXPECT_GT(rollouts, 100);
      EXPECT_GT(ended, 0);  // some rollouts left the lane before 30 steps
    }
  }
}

TEST(LaneEnv, ObservationOnHandBuiltConfiguration) {
  // Straight track along +x; car at offset d = 1 (left), heading 0.1 rad.
  EnvConfig c;
  LaneEnv env(StraightTrack(200, {1.0, 0.1}), c);
  const Observation obs = env.Reset();
  EXPECT_NEAR(obs[0], 1.0, 1e-12);  // |d|
  EXPECT_NEAR(obs[1], 0.1, 1e-12);  // ψ
  for (int k = 1; k <= 8; ++k) {
    // Point k·5 m ahead on the centerline is at (5k, 0); the car at (0, 1) heading 0.1.
    const double expected = std::atan2(-1.0, 5.0 * k) - 0.1;
    EXPECT_NEAR(obs[static_cast<std::size_t>(1 + k)], expected, 1e-12) << k;
  }
}

TEST(LaneEnv, StraightTrackHoldAdvancesExactly) {
  EnvConfig c;
  LaneEnv env(StraightTrack(300, {0.0, 0.0}), c);
  env.Reset();
  for (int n = 1; n <= 100; ++n) {
    const StepResult r = env.Step(kHoldAction);
    ASSERT_NEAR(env.state().x, n * c.speed * c.dt, 1e-9);
    ASSERT_NEAR(env.state().y, 0.0, 1e-12);
    ASSERT_NEAR(r.vars[reward::Var::kProgress], c.speed * c.dt, 1e-9);
    ASSERT_FALSE(r.terminated);
  }
}

TEST(LaneEnv, OffTrackExactlyWhenOffsetExceedsHalfWidth) {
  EnvConfig c;
  c.lane_half_width = 1.5;
  LaneEnv env(StraightTrack(500, {0.0, 0.05}), c);
  env.Reset();
  // Heading 0.05 rad drifts left by v·dt·sin(0.05) ≈ 0.05 m per step.
  while (!env.done()) {
    const StepResult r = env.Step(kHoldAction);
    EXPECT_EQ(r.terminated, std::abs(env.state().d) > c.lane_half_width);
    EXPECT_FALSE(r.truncated);
    EXPECT_EQ(r.vars.Flag(reward::Var::kOffTrack), r.terminated);
  }
  EXPECT_TRUE(env.state().terminated);
  EXPECT_GT(env.state().d, 1.5);
  EXPECT_LT(env.state().d, 1.5 + 0.06);
}

TEST(LaneEnv, TruncatesAtMaxSteps) {
  EnvConfig c;
  c.max_steps = 37;
  LaneEnv env(StraightTrack(500), c);
  env.Reset();
  int steps = 0;
  StepResult r;
  while (!env.done()) {
    r = env.Step(kHoldAction);
    ++steps;
  }
  EXPECT_EQ(steps, 37);
  EXPECT_TRUE(r.truncated);
  EXPECT_FALSE(r.terminated);
}

TEST(LaneEnv, TruncatesAtTrackEnd) {
  EnvConfig c;  // max_steps 1000 but the track is only 100 m long
  LaneEnv env(StraightTrack(100), c);
  env.Reset();
  StepResult r;
  while (!env.done()) r = env.Step(kHoldAction);
  EXPECT_TRUE(r.truncated);
  EXPECT_LT(env.state().t, 100);
  // Lookahead must still lie on the track at the last state.
  EXPECT_LE(env.state().s + 8 * c.lookahead, 100.0);
}

TEST(LaneEnv, SteeringIsClampedAndActionOrderIsPlusHoldMinus) {
  EnvConfig c;
  LaneEnv env(StraightTrack(2000), c);
  env.Reset();
  env.Step(0);
  EXPECT_NEAR(env.state().delta, 0.1, 1e-12);
  env.Step(2);
  env.Step(2);
  EXPECT_NEAR(env.state().delta, -0.1, 1e-12);
  c.lane_half_width = 100;  // hard left turns must not end the episode here
  LaneEnv env2(StraightTrack(2000), c);
  for (int i = 0; i < 8; ++i) env2.Step(0);
  EXPECT_NEAR(env2.state().delta, c.delta_max, 1e-12);
}

TEST(FastAtan2, MatchesLibmEverywhere) {
  Rng rng(5);
  double worst = 0;
  for (int i = 0; i < 200000; ++i) {
    const double scale = std::pow(10.0, rng.Uniform(-6, 6));
    const double y = rng.Uniform(-1, 1) * scale, x = rng.Uniform(-1, 1) * scale;
    worst = std::max(worst, std::abs(FastAtan2(y, x) - std::atan2(y, x)));
  }
  EXPECT_LT(worst, 4e-15);
  EXPECT_EQ(FastAtan2(0.0, 0.0), 0.0);
  EXPECT_NEAR(FastAtan2(0.0, -1.0), std::numbers::pi, 1e-15);
  EXPECT_NEAR(FastAtan2(1.0, 0.0), std::numbers::pi / 2, 1e-15);
  EXPECT_NEAR(FastAtan2(-1.0, -1.0), -3 * std::numbers::pi / 4, 1e-15);
}

TEST(Angles, WrapToHalfOpenInterval) {
  EXPECT_NEAR(WrapAngle(3 * std::numbers::pi), std::numbers::pi, 1e-12);
  EXPECT_NEAR(WrapAngle(-std::numbers::pi), std::numbers::pi, 1e-12);
  EXPECT_NEAR(WrapAngle(0.5), 0.5, 0);
  EXPECT_NEAR(WrapAngle(-7.0), -7.0 + 2 * std::numbers::pi, 1e-12);
}

}  // namespace
}  // namespace ra::sim
