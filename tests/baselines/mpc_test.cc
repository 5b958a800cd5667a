// The MPC reference on small worlds: a straight track from an offset, the default seeded
// tracks (bound against the discrete references), an impossible track.
#include <cmath>
#include <cstdlib>
#include <memory>
#include <vector>

#include <gtest/gtest.h>

#include "baselines/continuous_drive.h"
#include "baselines/mpc.h"
#include "baselines/reference_policies.h"
#include "sim/episode.h"
#include "sim/lane_env.h"

namespace ra::baselines {
namespace {

bool Sanitized() { return std::getenv("RA_SANITIZED") != nullptr; }

std::shared_ptr<const sim::Track> StraightTrack(double length, double offset, double heading) {
  std::vector<sim::TrackPoint> pts;
  for (int i = 0; i * 0.5 <= length; ++i) pts.push_back({i * 0.5, 0.0, 0.0, 0.0});
  return std::make_shared<const sim::Track>(sim::Track::FromPoints(pts, 0.5, {offset, heading}));
}

TEST(ContinuousDriveTest, ReproducesLaneEnvForDiscreteIncrements) {
  sim::EnvConfig config;
  config.max_steps = 200;
  sim::LaneEnv env = sim::LaneEnv::ForSeed(3, config);
  ContinuousDrive drive(env);
  const int actions[] = {0, 0, 1, 2, 2, 2, 1, 0};
  for (int t = 0; t < 120 && !env.done(); ++t) {
    const int a = actions[t % 8];
    env.Step(a);
    drive.Step(sim::kActionSign[static_cast<std::size_t>(a)] * config.steer_step);
    ASSERT_NEAR(drive.state().x, env.state().x, 1e-9);
    ASSERT_NEAR(drive.state().y, env.state().y, 1e-9);
    ASSERT_NEAR(drive.state().d, env.state().d, 1e-9);
    ASSERT_EQ(drive.state().truncated, env.state().truncated);
  }
}

TEST(MpcTest, StraightTrackFromOffsetConvergesToCentreWithinBounds) {
  sim::EnvConfig env;
  env.max_steps = 150;
  MpcProblem p{StraightTrack(400, 0.45, 0.08), env, nullptr, {}};
  for (MpcMode mode : {MpcMode::kFull, MpcMode::kReceding}) {
    MpcConfig c;
    c.mode = mode;
    c.horizon = 30;
    auto r = SolveMpc(p, c);
    ASSERT_TRUE(r.has_value()) << r.error().message;
    EXPECT_TRUE(solvers::Converged(r->status)) << r->reason;
    EXPECT_EQ(r->steps_in_lane, 150);
    ASSERT_EQ(r->trajectory.size(), 150u);
    double prev_delta = 0;
    for (const MpcStep& s : r->trajectory) {
      EXPECT_LE(std::abs(s.d), env.lane_half_width - c.lane_margin + 1e-6);
      EXPECT_LE(std::abs(s.delta), env.delta_max + 1e-9);
      EXPECT_LE(std::abs(s.ddelta), env.steer_step + 1e-9);
      EXPECT_NEAR(s.delta - prev_delta, s.ddelta, 1e-9);
      prev_delta = s.delta;
    }
    const MpcStep& last = r->trajectory.back();
    EXPECT_LT(std::abs(last.d), 1e-3) << MpcModeName(mode);
    EXPECT_LT(std::abs(last.psi), 1e-3);
  }
}

TEST(MpcTest, FullTrackingBoundsDiscreteReferencesOnSeededTracks) {
  const sim::EnvConfig env;
  const int seeds = Sanitized() ? 2 : 10;
  for (int seed = 0; seed < seeds; ++seed) {
    auto track = std::make_shared<const sim::Track>(sim::Track::Generate(seed, env));
    MpcProblem p{track, env, nullptr, {}};
    MpcConfig c;
    auto r = SolveMpc(p, c);
    ASSERT_TRUE(r.has_value());
    EXPECT_EQ(r->status, solvers::SolveStatus::kOptimal) << "seed " << seed << ": " << r->reason;
    EXPECT_EQ(r->steps_in_lane, env.max_steps) << "seed " << seed;
    EXPECT_LT(r->lane_model_error_m, 5e-3);
    for (const char* name : {"pure-pursuit", "hold"}) {
      sim::LaneEnv lane(track, env);
      auto policy = MakeReferencePolicy(name);
      const sim::EpisodeResult e = sim::RunEpisode(lane, **policy, {.record_trace = true});
      const double cost = TrackingCost(e.trace, r->horizon_steps, c.w_d, c.w_psi,
                                       env.lane_half_width);
      EXPECT_LE(r->tracking_cost, cost) << "seed " << seed << " vs " << name;
    }
  }
}

TEST(MpcTest, ImpossibleTrackIsInfeasibleNotACrash) {
  sim::EnvConfig env;
  env.delta_max = 0.02;     // turning radius ≈ 140 m ...
  env.kappa_max = 1.0 / 15;  // ... against 15 m bends
  env.straight_prob = 0;
  env.max_steps = 300;
  auto track = std::make_shared<const sim::Track>(sim::Track::Generate(4, env));
  MpcConfig c;
  c.time_limit_s = 20;
  auto r = SolveMpc(MpcProblem{track, env, nullptr, {}}, c);
  ASSERT_TRUE(r.has_value());
  // Under sanitizers (3-5x slower) the solver may hit the time limit first: still a
  // result with its status, not a hang.
  EXPECT_TRUE(r->status == solvers::SolveStatus::kInfeasible ||
              r->status == solvers::SolveStatus::kFailed ||
              (Sanitized() && r->status == solvers::SolveStatus::kTimeout))
      << solvers::SolveStatusName(r->status) << ": " << r->reason;
  EXPECT_FALSE(r->reason.empty());
  EXPECT_LT(r->wall_s, c.time_limit_s * 2 + 5);
  EXPECT_LT(r->steps_in_lane, env.max_steps);
}

TEST(MpcTest, SameInputsSameResult) {
  sim::EnvConfig env;
  env.max_steps = 200;
  auto track = std::make_shared<const sim::Track>(sim::Track::Generate(7, env));
  const MpcProblem p{track, env, nullptr, {}};
  auto a = SolveMpc(p, MpcConfig{});
  auto b = SolveMpc(p, MpcConfig{});
  ASSERT_TRUE(a && b);
  EXPECT_EQ(a->iterations, b->iterations);
  ASSERT_EQ(a->trajectory.size(), b->trajectory.size());
  EXPECT_EQ(a->trajectory.back().x, b->trajectory.back().x);
}

TEST(MpcConfigTest, JsonRoundTripAndValidation) {
  MpcConfig c;
  c.mode = MpcMode::kReceding;
  c.horizon = 25;
  c.objective = MpcObjective::kReward;
  c.quantize = true;
  auto back = MpcConfigFromJson(ToJson(c));
  ASSERT_TRUE(back.has_value());
  EXPECT_EQ(ToJson(*back), ToJson(c));
  EXPECT_FALSE(MpcConfigFromJson({{"horizon", 0}}).has_value());
  EXPECT_FALSE(MpcConfigFromJson({{"mode", "sideways"}}).has_value());
  auto unknown = MpcConfigFromJson({{"horizn", 3}});
  ASSERT_FALSE(unknown.has_value());
  EXPECT_NE(unknown.error().message.find("horizn"), std::string::npos);
}

}  // namespace
}  // namespace ra::baselines
