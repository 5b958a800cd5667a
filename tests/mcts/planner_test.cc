#include "mcts/uct_planner.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <memory>
#include <tuple>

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
  // Right turns (action 2) move the car toward the centre: its first steering action
  // within the first few steps is a right turn (over a 30-step horizon a step or two of
  // holding costs little), and its heading then points toward the centre.
  std::size_t first_steer = 0;
  while (first_steer < r.trace.size() && r.trace[first_steer].action == sim::kHoldAction) ++first_steer;
  ASSERT_LT(first_steer, 6u);
  EXPECT_EQ(r.trace[first_steer].action, 2);
  for (std::size_t t = first_steer; t < first_steer + 5; ++t) EXPECT_LT(r.trace[t].psi, 0.0) << t;
  EXPECT_LT(r.trace[10].d, 0.8);
  EXPECT_LT(std::abs(r.trace.back().d), 0.2);
}

TEST(UctPlanner, ReuseKeepsTheChosenSubtreeAndItsStateMatchesTheRealEpisode) {
  sim::EnvConfig env_config;
  sim::LaneEnv env = sim::LaneEnv::ForSeed(3, env_config, Reward("off_track ? -1 : 1"));
  MctsConfig config;
  config.iterations = 60;
  config.reuse = true;
  UctPlanner planner(config);
  planner.BeginEpisode(env, 7);
  for (int i = 0; i < 10; ++i) {
    const int action = planner.Decide(env);
    env.Advance(action);
    const sim::EnvState& root = planner.tree().state(0);
    ASSERT_EQ(root.x, env.state().x);
    ASSERT_EQ(root.y, env.state().y);
    ASSERT_EQ(root.t, env.state().t);
    ASSERT_GT(planner.tree().root().visits, 0);  // reused, not rebuilt
  }
}

TEST(UctPlanner, WithoutReuseEveryDecisionSearchesAFreshTreeWithinTheHorizon) {
  sim::EnvConfig env_config;
  sim::LaneEnv env = sim::LaneEnv::ForSeed(3, env_config, Reward("off_track ? -1 : 1 - abs(d)"));
  MctsConfig config;
  config.iterations = 120;
  config.depth = 6;
  config.decision_budget = DecisionBudget::kFixed;  // every search spends K
  UctPlanner planner(config);
  planner.BeginEpisode(env, 7);
  for (int i = 0; i < 5; ++i) {
    planner.Search(env);
    const SearchTree& tree = planner.tree();
    EXPECT_EQ(tree.state(0).t, env.state().t);
    EXPECT_EQ(tree.root().visits, 120);  // K iterations, nothing carried over
    EXPECT_LE(tree.size(), 1 + 120);  // at most one new node per iteration
    const auto nodes = tree.ToJson();
    int deepest = 0;
    for (const auto& n : nodes) deepest = std::max(deepest, n["depth"].get<int>());
    EXPECT_LE(deepest, 6);  // a node H steps below the root is never expanded
    env.Advance(planner.Commit());
  }
}

// root → A (r = 10) → B (r = 1, terminal), γ = 0.5, and a second child C (r = 2) of A
// whose rollout returned 4: the values every node must hold, by hand.
TEST(SearchTree, BackupGivesEachNodeItsOwnRewardPlusDiscountedValueBelow) {
  SearchTree tree;
  tree.Reset(sim::EnvState{});
  const int a = tree.AddChild(0, 0, sim::EnvState{}, 10.0, false);
  const int b = tree.AddChild(a, 1, sim::EnvState{}, 1.0, true);
  ValueRange range;
  // B is terminal: its value is its reward, its future 0.
  ASSERT_TRUE(tree.Backup(b, 1.0, 0.5, range));
  EXPECT_EQ(tree.node(b).MeanValue(), 1.0);
  EXPECT_EQ(tree.node(a).MeanValue(), 10.5);  // 10 + 0.5 · 1, not 1 + 0.5 · 1
  EXPECT_EQ(tree.root().MeanValue(), 5.25);   // 0 + 0.5 · 10.5
  const int c = tree.AddChild(a, 2, sim::EnvState{}, 2.0, false);
  ASSERT_TRUE(tree.Backup(c, 2.0 + 0.5 * 4.0, 0.5, range));
  EXPECT_EQ(tree.node(c).MeanValue(), 4.0);
  EXPECT_EQ(tree.node(a).MeanValue(), (10.5 + 12.0) / 2);   // second return 10 + 0.5 · 4
  EXPECT_EQ(tree.root().MeanValue(), (5.25 + 6.0) / 2);     // 0.5 · 12
  EXPECT_EQ(tree.root().visits, 2);
  EXPECT_EQ(tree.node(a).visits, 2);
  EXPECT_EQ(tree.node(b).visits, 1);
  EXPECT_EQ(range.min, 1.0);
  EXPECT_EQ(range.max, 12.0);
  // A second backup through the terminal node adds the same value again.
  ASSERT_TRUE(tree.Backup(b, 1.0, 0.5, range));
  EXPECT_EQ(tree.node(b).MeanValue(), 1.0);
  EXPECT_EQ(tree.node(a).MeanValue(), (10.5 + 12.0 + 10.5) / 3);
}

TEST(SearchTree, BackupReportsAnOverflowingValue) {
  SearchTree tree;
  tree.Reset(sim::EnvState{});
  const int a = tree.AddChild(0, 0, sim::EnvState{}, 1.5e308, false);
  ValueRange range;
  EXPECT_FALSE(tree.Backup(a, 1.5e308 + 0.99 * 1.5e308, 0.99, range));
}

TEST(UctPlanner, WithHorizonOneEveryRootChildsMeanIsItsReward) {
  sim::EnvConfig env_config;
  sim::LaneEnv env = sim::LaneEnv::ForSeed(2, env_config, Reward("off_track ? -5 : 1 - abs(d) - abs(psi)"));
  MctsConfig config;
  config.iterations = 90;
  config.depth = 1;
  UctPlanner planner(config);
  planner.BeginEpisode(env, 3);
  for (int i = 0; i < 4; ++i) {
    planner.Search(env);
    const SearchTree& tree = planner.tree();
    EXPECT_EQ(tree.size(), 4);  // the root and its three children, nothing deeper
    for (int child : tree.root().children) {
      ASSERT_NE(child, kNoNode);
      EXPECT_EQ(tree.node(child).MeanValue(), tree.node(child).reward);
      EXPECT_GT(tree.node(child).visits, 1);
    }
    env.Advance(planner.Commit());
  }
  EXPECT_EQ(planner.sim_steps(), 4 * 3);  // one expansion per child, no rollouts
}

// One step before the truncation every child is terminal: iterations simulate nothing
// once the root is expanded. A sim_steps budget must still end.
TEST(UctPlanner, SimStepBudgetEndsWhenIterationsSimulateNothing) {
  sim::EnvConfig env_config;
  env_config.max_steps = 5;
  sim::LaneEnv env = sim::LaneEnv::ForSeed(1, env_config, Reward("1 - abs(d)"));
  for (int i = 0; i < 4; ++i) env.Advance(sim::kHoldAction);
  MctsConfig config;
  config.budget = BudgetKind::kSimSteps;
  config.sim_steps = 100;
  UctPlanner planner(config);
  planner.BeginEpisode(env, 1);
  planner.Search(env);
  EXPECT_EQ(planner.sim_steps(), 3);        // the three expansions
  EXPECT_LE(planner.iterations(), 100);     // each empty iteration still used the budget
  EXPECT_GE(planner.iterations(), 98);
  for (int child : planner.tree().root().children) EXPECT_TRUE(planner.tree().node(child).terminal);
}

TEST(UctPlanner, StopFlagEndsALongSearchAtOnce) {
  sim::EnvConfig env_config;
  sim::LaneEnv env = sim::LaneEnv::ForSeed(1, env_config, Reward("1 - abs(d)"));
  MctsConfig config;
  config.iterations = kMaxIterations;
  std::atomic<bool> stop{true};
  UctPlanner planner(config);
  planner.set_stop(&stop);
  planner.BeginEpisode(env, 1);
  planner.Search(env);
  EXPECT_TRUE(planner.stopped());
  EXPECT_LE(planner.iterations(), 64);
}

TEST(UctPlanner, NonFiniteRewardStopsTheSearchAndSaysWhere) {
  sim::EnvConfig env_config;
  sim::LaneEnv env = sim::LaneEnv::ForSeed(1, env_config, Reward("0 - 1/0"));
  MctsConfig config;
  UctPlanner planner(config);
  planner.BeginEpisode(env, 1);
  planner.Search(env);
  ASSERT_TRUE(planner.failure().has_value());
  EXPECT_EQ(planner.failure()->what, "reward is -inf");
  EXPECT_EQ(planner.failure()->step, 1);
  EXPECT_EQ(planner.failure()->decision_step, 0);
  EXPECT_EQ(planner.iterations(), 1);
  // The variables are the transition's: speed 10 m/s, lane half-width from the config.
  EXPECT_EQ(planner.failure()->vars[reward::Var::kV], env_config.speed);
  EXPECT_EQ(planner.failure()->vars[reward::Var::kW], env_config.lane_half_width);
  EXPECT_EQ(planner.failure()->vars[reward::Var::kT], 1.0);
}

TEST(UctPlanner, OverflowingReturnIsANonFiniteFailureOnItsTransition) {
  sim::EnvConfig env_config;
  sim::LaneEnv env = sim::LaneEnv::ForSeed(1, env_config, Reward("1.5e308"));
  MctsConfig config;
  UctPlanner planner(config);
  planner.BeginEpisode(env, 1);
  planner.Search(env);
  ASSERT_TRUE(planner.failure().has_value());
  EXPECT_EQ(planner.failure()->what, "discounted return overflows");
  EXPECT_EQ(planner.failure()->reward, 1.5e308);
  // The leaf is step 1; the rollout's return is 1.5e308 after step 2 and overflows at step 3.
  EXPECT_EQ(planner.failure()->step, 3);
}

// With normalize the search sees only ratios of value differences, so a reward scaled by
// a positive constant drives exactly the same episode.
TEST(UctPlanner, NormalizedSearchIsInvariantToTheRewardsScale) {
  sim::EnvConfig env_config;
  env_config.max_steps = 120;
  MctsConfig config;
  config.iterations = 60;
  config.normalize = true;
  for (std::uint64_t seed = 0; seed < 3; ++seed) {
    std::vector<std::vector<int>> actions;
    for (const char* source : {"off_track ? -1 : 1 - abs(d)", "100 * (off_track ? -1 : 1 - abs(d))",
                               "0.25 * (off_track ? -1 : 1 - abs(d))"}) {
      sim::LaneEnv env = sim::LaneEnv::ForSeed(seed, env_config, Reward(source));
      MctsPolicy policy(config);
      const sim::EpisodeResult r = sim::RunEpisode(env, policy, {.record_trace = true});
      std::vector<int> a;
      for (const auto& row : r.trace) a.push_back(row.action);
      actions.push_back(a);
    }
    EXPECT_EQ(actions[0], actions[1]) << "seed " << seed;
    EXPECT_EQ(actions[0], actions[2]) << "seed " << seed;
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

// The rollout policy plays out every leaf: hold and pure pursuit are deterministic, so a
// leaf's rollout return does not depend on the RNG; greedy probes all three actions
// before each step (and counts those simulator steps; the chosen probe is the step).
TEST(UctPlanner, RolloutPoliciesPlayOutLeavesAndCountTheirSteps) {
  sim::EnvConfig env_config;
  sim::LaneEnv env = sim::LaneEnv::ForSeed(4, env_config, Reward("off_track ? -10 : 1 - abs(d)"));
  std::int64_t steps[4] = {};
  int i = 0;
  for (RolloutPolicy p : {RolloutPolicy::kRandom, RolloutPolicy::kHold, RolloutPolicy::kPurePursuit,
                          RolloutPolicy::kGreedy}) {
    MctsConfig config;
    config.iterations = 1;  // one expansion and one rollout of H − 1 steps
    config.rollout = p;
    UctPlanner planner(config);
    planner.BeginEpisode(env, 1);
    planner.Search(env);
    steps[i++] = planner.sim_steps();
  }
  // Random steering and holding leave this track's lane within the horizon (the episode
  // then ends the rollout); pure pursuit stays for all 1 + 29 steps.
  EXPECT_LT(steps[0], 30);
  EXPECT_LT(steps[1], 30);
  EXPECT_EQ(steps[2], 30);
  EXPECT_EQ(steps[3], 1 + 29 * 3);  // 3 probes; the step taken is the chosen probe
  // Two hold-rollout planners seeded differently agree on the root children's values
  // once each child is expanded (values depend on the rollout policy only).
  MctsConfig hold;
  hold.iterations = 3;
  hold.rollout = RolloutPolicy::kHold;
  UctPlanner a(hold), b(hold);
  a.BeginEpisode(env, 1);
  b.BeginEpisode(env, 99);
  a.Search(env);
  b.Search(env);
  for (int action = 0; action < sim::kNumActions; ++action) {
    const int ca = a.tree().root().children[static_cast<std::size_t>(action)];
    const int cb = b.tree().root().children[static_cast<std::size_t>(action)];
    ASSERT_NE(ca, kNoNode);
    ASSERT_NE(cb, kNoNode);
    EXPECT_EQ(a.tree().node(ca).MeanValue(), b.tree().node(cb).MeanValue());
  }
}

TEST(MctsConfig, RoundTripsAndRejectsBadValues) {
  MctsConfig c;
  c.iterations = 77;
  c.normalize = true;
  c.budget = BudgetKind::kSimSteps;
  c.decision_budget = DecisionBudget::kFixed;  // adaptive needs an iterations budget
  auto back = MctsConfigFromJson(ToJson(c));
  ASSERT_TRUE(back);
  EXPECT_EQ(ToJson(*back), ToJson(c));
  EXPECT_FALSE(MctsConfigFromJson({{"iterations", 0}}));
  EXPECT_FALSE(MctsConfigFromJson({{"iterations", kMaxIterations + 1}}));
  EXPECT_FALSE(MctsConfigFromJson({{"gamma", 1.5}}));
  EXPECT_FALSE(MctsConfigFromJson({{"budget", "forever"}}));
  auto depth0 = MctsConfigFromJson({{"depth", 0}});
  ASSERT_FALSE(depth0);
  EXPECT_EQ(depth0.error().field, "mcts.depth");
  auto reuse = MctsConfigFromJson({{"reuse", true}});
  ASSERT_TRUE(reuse);
  EXPECT_TRUE(reuse->reuse);
  EXPECT_FALSE(MctsConfigFromJson({{"reuse", 1}}));
  auto greedy = MctsConfigFromJson({{"rollout", "greedy"}});
  ASSERT_TRUE(greedy);
  EXPECT_EQ(greedy->rollout, RolloutPolicy::kGreedy);
  EXPECT_EQ(ToJson(*greedy)["rollout"], "greedy");
  auto rollout = MctsConfigFromJson({{"rollout", "smart"}});
  ASSERT_FALSE(rollout);
  EXPECT_EQ(rollout.error().field, "mcts.rollout");
  auto unknown = MctsConfigFromJson({{"iters", 5}});
  ASSERT_FALSE(unknown);
  EXPECT_EQ(unknown.error().field, "mcts.iters");
  MctsConfig bad;
  bad.c = std::nan("");
  auto s = bad.Validate();
  ASSERT_FALSE(s);
  EXPECT_EQ(s.error().field, "mcts.c");
}

// The adaptive per-decision budget: a decision never stops before min_iterations, never
// spends more than K, stops early on an easy track, and with min_iterations = K it is the
// fixed budget exactly (same actions, same iterations).
TEST(UctPlanner, AdaptiveBudgetStopsDecisionsEarlyWithinItsBounds) {
  sim::EnvConfig env_config;
  env_config.max_steps = 60;
  auto reward = Reward("off_track ? -10 : (vx * cos(psi) - abs(d)) * 0.1");
  MctsConfig fixed;
  fixed.decision_budget = DecisionBudget::kFixed;
  MctsConfig adaptive = fixed;
  adaptive.decision_budget = DecisionBudget::kAdaptive;
  MctsConfig adaptive_at_k = adaptive;
  adaptive_at_k.min_iterations = fixed.iterations;
  sim::EnvConfig c = env_config;
  auto run = [&](const MctsConfig& config) {
    sim::LaneEnv env = sim::LaneEnv::ForSeed(2, c, reward);
    MctsPolicy policy(config);
    sim::EpisodeResult r = sim::RunEpisode(env, policy, {.record_trace = true});
    return std::make_tuple(r, policy.planning_iterations(), policy.planning_decisions());
  };
  const auto [rf, itf, df] = run(fixed);
  const auto [ra, ita, da] = run(adaptive);
  const auto [rk, itk, dk] = run(adaptive_at_k);
  EXPECT_EQ(df, 60);
  EXPECT_EQ(itf, 60 * fixed.iterations);
  EXPECT_EQ(da, 60);
  EXPECT_LT(ita, itf);                             // the lane is easy at 10 m/s: decisions stop early
  EXPECT_GE(ita, da * adaptive.min_iterations);    // none before min_iterations
  EXPECT_FALSE(ra.off_track);
  ASSERT_EQ(rk.trace.size(), rf.trace.size());     // min_iterations = K: the fixed budget
  for (std::size_t t = 0; t < rf.trace.size(); ++t) EXPECT_EQ(rk.trace[t].action, rf.trace[t].action) << t;
  EXPECT_EQ(itk, itf);
  EXPECT_EQ(dk, df);
}

// Rule 4: where every action earns the same, the choice does not matter and a decision
// stops at its first two checks from min_iterations; without the rule (indifference 0)
// nothing else is clear on such a tree and the search runs on.
TEST(UctPlanner, AdaptiveBudgetStopsWhereTheChoiceDoesNotMatter) {
  sim::EnvConfig env_config;
  MctsConfig config;
  config.decision_budget = DecisionBudget::kAdaptive;
  config.depth = 3;  // nothing leaves the lane within 3 steps: every action's return is 1 + γ + γ²
  config.rollout = RolloutPolicy::kHold;
  auto iterations = [&](double indifference) {
    MctsConfig c = config;
    c.indifference = indifference;
    sim::LaneEnv env = sim::LaneEnv::ForSeed(1, env_config, Reward("1"));
    UctPlanner planner(c);
    planner.BeginEpisode(env, 1);
    planner.Search(env);
    return planner.iterations();
  };
  EXPECT_EQ(iterations(0.05), config.min_iterations + 10);  // checks at min and min + 10
  EXPECT_GT(iterations(0.0), 100);
}

TEST(MctsConfig, DecisionBudgetFieldsRoundTripAndAreChecked) {
  auto c = MctsConfigFromJson(
      {{"decision_budget", "adaptive"}, {"min_iterations", 30}, {"stop_confidence", 0.99}, {"stable_iterations", 40}});
  ASSERT_TRUE(c) << c.error().message;
  EXPECT_EQ(c->decision_budget, DecisionBudget::kAdaptive);
  EXPECT_EQ(c->min_iterations, 30);
  EXPECT_EQ(c->stable_iterations, 40);
  const nlohmann::json j = ToJson(*c);
  EXPECT_EQ(j["decision_budget"], "adaptive");
  EXPECT_EQ(j["stop_confidence"], 0.99);
  EXPECT_EQ(MctsConfig{}.decision_budget, DecisionBudget::kAdaptive);  // the default (docs/mcts.md)
  auto bad = MctsConfigFromJson({{"decision_budget", "adaptive"}, {"stop_confidence", 1.0}});
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.error().field.find("stop_confidence"), std::string::npos);
  auto steps = MctsConfigFromJson({{"decision_budget", "adaptive"}, {"budget", "sim_steps"}});
  ASSERT_FALSE(steps);
  EXPECT_EQ(steps.error().field, "mcts.decision_budget");
  EXPECT_FALSE(MctsConfigFromJson({{"decision_budget", "sometimes"}}));
  auto steps_only = MctsConfigFromJson({{"budget", "sim_steps"}});  // no K to stop before: fixed
  ASSERT_TRUE(steps_only) << steps_only.error().message;
  EXPECT_EQ(steps_only->decision_budget, DecisionBudget::kFixed);
  EXPECT_FALSE(MctsConfigFromJson({{"indifference", 0.6}}));
  EXPECT_FALSE(MctsConfigFromJson({{"indifference", -0.1}}));
}

}  // namespace
}  // namespace ra::mcts
