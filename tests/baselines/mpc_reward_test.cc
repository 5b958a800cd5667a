// The `reward` objective: maximising paper reward 3 along the track bounds what MCTS
// collects with the same reward on the same track (small MCTS budget keeps it fast).
#include <cstdlib>
#include <fstream>
#include <memory>
#include <sstream>

#include <gtest/gtest.h>

#include "baselines/mpc.h"
#include "mcts/mcts_policy.h"
#include "reward/compiled_reward.h"
#include "sim/episode.h"
#include "sim/lane_env.h"

namespace ra::baselines {
namespace {

std::string ReadSpec(const std::string& name) {
  std::ifstream in(std::string(RA_SOURCE_DIR) + "/reward/specs/" + name);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(MpcRewardTest, PaperReward3ReturnBoundsMcts) {
  const std::string source = ReadSpec("paper_r3.rwd");
  ASSERT_FALSE(source.empty());
  auto compiled = reward::Compile(source, {}, {.smooth_epsilon = MpcConfig{}.smooth_epsilon});
  ASSERT_TRUE(compiled.has_value()) << compiled.error().message;
  auto r3 = std::make_shared<const reward::CompiledReward>(std::move(*compiled));
  sim::EnvConfig env;
  env.max_steps = std::getenv("RA_SANITIZED") ? 150 : 300;
  mcts::MctsConfig mc;
  mc.iterations = 40;
  const int seeds = std::getenv("RA_SANITIZED") ? 2 : 5;
  for (int seed = 0; seed < seeds; ++seed) {
    auto track = std::make_shared<const sim::Track>(sim::Track::Generate(seed, env));
    MpcConfig c;
    c.objective = MpcObjective::kReward;
    MpcProblem p{track, env, r3, {{"r3", r3}}};
    auto r = SolveMpc(p, c);
    ASSERT_TRUE(r.has_value());
    EXPECT_TRUE(solvers::Converged(r->status)) << "seed " << seed << ": " << r->reason;
    EXPECT_EQ(r->steps_in_lane, env.max_steps);
    sim::LaneEnv lane(track, env, r3);
    mcts::MctsPolicy policy(mc);
    const sim::EpisodeResult e = sim::RunEpisode(lane, policy);
    ASSERT_EQ(r->returns.size(), 1u);
    EXPECT_GE(r->returns[0].second, e.total_reward) << "seed " << seed;
  }
}

}  // namespace
}  // namespace ra::baselines
