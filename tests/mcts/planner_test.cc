#include "mcts/uct_planner.h"

#include <cmath>
#include <memory>

#include <gtest/gtest.h>

#include "mcts/mcts_policy.h"
#include "reward/compiled_reward.h"
#include "sim/episode.h"
#include "test_tracks.h"

namespace ra::mcts {
namespace {

std::shared_ptr<const reward::CompiledReward> Reward(const char* source) {
  auto r = reward::Compile(source);
  EXPECT_TRUE(r) << source << ": " << r.error().message;
  return std::make_shared<const reward::CompiledReward>(std::move(*r));
}

TEST(UctPlanner, SteersAnOffsetCarBackToTheCenterOfAStraightTrack) {
  sim::EnvConfig env_config;
  env_config.max_steps = 120;
  // -abs(d) is all-negative in the lane, so ending the episode early pays (the audit's
  // negative-living warning): random rollouts that leave the lane score best, and in a
  // narrow lane the planner rightly drives out. With the lane edge 50 m away no rollout
  // can end early and centring is the optimum. Returns of this reward are O(100), so
  // `normalize` puts them on the scale the exploration constant is meant for.
  env_config.lane_half_width = 50.0;
  auto track = sim::testing::StraightTrack(400, {1.0, 0.0});  // 1 m left of center
  sim::LaneEnv env(track, env_config, Reward("-abs(d)"));
  MctsConfig config;
  config.iterations = 300;
  config.normalize = true;
  MctsPolicy policy(config);
  const sim::EpisodeResult r = sim::RunEpisode(env, policy, {.record_trace = true});
  ASSERT_FALSE(r.off_track);
  // Right turns (action 2) move the car toward the centre: it turns right first, and
  // its heading points toward the centre until it gets there.
  EXPECT_EQ(r.trace[0].action, 2);
  for (int t = 1; t < 5; ++t) EXPECT_LT(r.trace[static_cast<std::size_t>(t)].psi, 0.0) << t;
  EXPECT_LT(r.trace[10].d, 0.8);
  EXPECT_LT(std::abs(r.trace.back().d), 0.2);
}

TEST(UctPlanner, KeepsTheChosenSubtreeAndItsStateMatchesTheRealEpisode) {
  sim::EnvConfig env_config;
  sim::LaneEnv env = sim::LaneEnv::ForSeed(3, env_config, Reward("off_track ? -1 : 1"));
  MctsConfig config;
  config.iterations = 60;
  UctPlanner planner(config);
  planner.BeginEpisode(env, 7);
  for (int i = 0; i < 10; ++i) {
    const int action = planner.Decide(env);
    env.Advance(action);
    const sim::EnvState& root = planner.tree().root().state;
    ASSERT_EQ(root.x, env.state().x);
    ASSERT_EQ(root.y, env.state().y);
    ASSERT_EQ(root.t, env.state().t);
    ASSERT_GT(planner.tree().root().visits, 0);  // reused, not rebuilt
  }
}

TEST(UctPlanner, RootVisitsEqualIterationsAndChildrenSumToThem) {
  sim::EnvConfig env_config;
  sim::LaneEnv env = sim::LaneEnv::ForSeed(1, env_config, Reward("1 - abs(d)"));
  MctsConfig config;
  config.iterations = 150;
  UctPlanner planner(config);
  planner.BeginEpisode(env, 1);
  planner.Search(env);
  const SearchTree& tree = planner.tree();
  EXPECT_EQ(tree.root().visits, 150);
  std::int64_t children = 0;
  for (int c : tree.root().children) {
    ASSERT_NE(c, kNoNode);
    children += tree.node(c).visits;
  }
  EXPECT_EQ(children, 150);
  const auto j = tree.ToJson();
  EXPECT_EQ(static_cast<int>(j.size()), tree.size());
  EXPECT_EQ(j[0]["parent"], -1);
  EXPECT_TRUE(j[1].contains("state"));
}

TEST(UctPlanner, SimStepBudgetBoundsTheSearch) {
  sim::EnvConfig env_config;
  sim::LaneEnv env = sim::LaneEnv::ForSeed(1, env_config, Reward("1 - abs(d)"));
  MctsConfig config;
  config.budget = BudgetKind::kSimSteps;
  config.sim_steps = 500;
  UctPlanner planner(config);
  planner.BeginEpisode(env, 1);
  planner.Search(env);
  EXPECT_GE(planner.sim_steps(), 500);
  EXPECT_LT(planner.sim_steps(), 500 + config.depth + 2);
}

TEST(UctPlanner, ReplayFromRootGivesTheSameSearchAsClonePerNode) {
  sim::EnvConfig env_config;
  sim::LaneEnv env = sim::LaneEnv::ForSeed(2, env_config, Reward("off_track ? -10 : 1 - abs(d)"));
  MctsConfig config;
  config.iterations = 80;
  UctPlanner clone(config, StateMode::kClonePerNode), replay(config, StateMode::kReplayFromRoot);
  clone.BeginEpisode(env, 5);
  replay.BeginEpisode(env, 5);
  for (int i = 0; i < 5; ++i) {
    const int a = clone.Decide(env);
    ASSERT_EQ(a, replay.Decide(env));
    env.Advance(a);
  }
  EXPECT_GT(replay.sim_steps(), clone.sim_steps());  // replay pays for the path
}

TEST(MctsConfig, RoundTripsAndRejectsBadValues) {
  MctsConfig c;
  c.iterations = 77;
  c.normalize = true;
  c.budget = BudgetKind::kSimSteps;
  auto back = MctsConfigFromJson(ToJson(c));
  ASSERT_TRUE(back);
  EXPECT_EQ(ToJson(*back), ToJson(c));
  EXPECT_FALSE(MctsConfigFromJson({{"iterations", 0}}));
  EXPECT_FALSE(MctsConfigFromJson({{"iterations", kMaxIterations + 1}}));
  EXPECT_FALSE(MctsConfigFromJson({{"gamma", 1.5}}));
  EXPECT_FALSE(MctsConfigFromJson({{"budget", "forever"}}));
  auto unknown = MctsConfigFromJson({{"iters", 5}});
  ASSERT_FALSE(unknown);
  EXPECT_EQ(unknown.error().field, "mcts.iters");
  MctsConfig bad;
  bad.c = std::nan("");
  auto s = bad.Validate();
  ASSERT_FALSE(s);
  EXPECT_EQ(s.error().field, "mcts.c");
}

}  // namespace
}  // namespace ra::mcts
