#include "learnability/learnability.h"

#include <atomic>
#include <memory>

#include <gtest/gtest.h>

#include "learnability/learner_order.h"
#include "learnability/rank_axis.h"
#include "mcts/rank.h"
#include "reward/compiled_reward.h"

namespace ra::learnability {
namespace {

std::shared_ptr<const reward::CompiledReward> Reward(const char* source) {
  auto r = reward::Compile(source);
  EXPECT_TRUE(r.has_value());
  return std::make_shared<const reward::CompiledReward>(std::move(*r));
}

// A lane too wide to leave within the prefixes, and a two-step horizon, so that a reward
// paying for the action itself is the only thing that tells actions apart.
struct World {
  sim::EnvConfig env;
  mcts::MctsConfig mcts;
  LearnabilityConfig config;
  World() {
    env.lane_half_width = 50;
    env.max_steps = 200;
    mcts.depth = 2;
    mcts.iterations = 200;
    config.tracks = 3;
    config.planner_states = 4;
    config.random_states = 4;
    config.prefix_steps = 16;
    config.threads = 1;
  }
};

// Pays 1 for holding the wheel: its one-step signal points at "hold" in every state.
constexpr const char* kHoldBonus = "abs(ddelta) < 0.01 ? 1 : 0";
// The same value whatever the car does in the lane.
constexpr const char* kConstant = "1";

TEST(LearnabilityTest, OneStepSignalSolvesAtKOneFlatSignalOnlyAtChance) {
  World w;
  auto hold = Measure(Reward(kHoldBonus), w.env, w.mcts, 0, 3, w.config);
  ASSERT_TRUE(hold.has_value()) << hold.error().message;
  EXPECT_GE(hold->greedy_fraction.at(1), 0.95);
  EXPECT_EQ(hold->effective_horizon, 1);
  EXPECT_FALSE(hold->above_max_k);
  EXPECT_LE(hold->chance_fraction, 0.5);  // the planner singles out "hold"
  EXPECT_GT(hold->action_gap, 1.0) << ToJson(*hold).dump();

  auto flat = Measure(Reward(kConstant), w.env, w.mcts, 0, 3, w.config);
  ASSERT_TRUE(flat.has_value()) << flat.error().message;
  EXPECT_NEAR(flat->greedy_fraction.at(1), flat->chance_fraction, 0.15);
  EXPECT_EQ(flat->action_gap, 0.0) << ToJson(*flat).dump();  // no rollout tells the actions apart
  EXPECT_GT(hold->greedy_fraction.at(1) - hold->chance_fraction,
            flat->greedy_fraction.at(1) - flat->chance_fraction + 0.3);
}

TEST(LearnabilityTest, SameNumbersAtAnyThreadCount) {
  World w;
  w.mcts.depth = 10;
  w.env.lane_half_width = 1.5;
  auto reward = Reward("1 - abs(d)");
  w.config.threads = 1;
  auto one = Measure(reward, w.env, w.mcts, 5, 3, w.config);
  w.config.threads = 3;
  auto three = Measure(reward, w.env, w.mcts, 5, 3, w.config);
  ASSERT_TRUE(one.has_value() && three.has_value());
  nlohmann::json a = ToJson(*one), b = ToJson(*three);
  a.erase("cpu_s");
  b.erase("cpu_s");
  a["config"].erase("threads");
  b["config"].erase("threads");
  EXPECT_EQ(a, b);
}

// The optimal set is the full-budget planner's: a ranking planned with the adaptive budget
// measures the same learnability as one planned with K every decision.
TEST(LearnabilityTest, JudgesWithTheFullBudgetWhateverTheRankingsBudget) {
  World w;
  w.mcts.depth = 10;
  w.env.lane_half_width = 1.5;
  auto reward = Reward("1 - abs(d)");
  w.mcts.decision_budget = mcts::DecisionBudget::kFixed;
  auto fixed = Measure(reward, w.env, w.mcts, 5, 3, w.config);
  w.mcts.decision_budget = mcts::DecisionBudget::kAdaptive;
  auto adaptive = Measure(reward, w.env, w.mcts, 5, 3, w.config);
  ASSERT_TRUE(fixed.has_value() && adaptive.has_value());
  EXPECT_EQ(fixed->sim_steps, adaptive->sim_steps);
  nlohmann::json a = ToJson(*fixed), b = ToJson(*adaptive);
  a.erase("cpu_s");
  b.erase("cpu_s");
  EXPECT_EQ(a, b);
}

TEST(LearnabilityTest, JsonFieldsInRange) {
  World w;
  w.env.lane_half_width = 1.5;
  w.mcts.depth = 10;
  auto l = Measure(Reward("1 - abs(d)"), w.env, w.mcts, 0, 2, w.config);
  ASSERT_TRUE(l.has_value());
  const nlohmann::json j = ToJson(*l);
  EXPECT_EQ(j["tracks"], 2);  // capped by the ranking's tracks
  EXPECT_EQ(j["states"].get<int>(), l->states);
  EXPECT_GT(l->states, 0);
  for (const char* k : {"1", "2", "4"}) {
    ASSERT_TRUE(j["greedy_fraction"].contains(k)) << k;
    const double f = j["greedy_fraction"][k];
    EXPECT_GE(f, 0.0);
    EXPECT_LE(f, 1.0);
  }
  const int eh = j["effective_horizon"];
  EXPECT_TRUE(eh == 1 || eh == 2 || eh == 4 || eh == 5) << eh;
  EXPECT_EQ(j["effective_horizon_above_max_k"].get<bool>(), eh == 5);
  const int lo = j["effective_horizon_ci95"][0], hi = j["effective_horizon_ci95"][1];
  EXPECT_LE(lo, hi);
  EXPECT_GE(lo, 1);
  EXPECT_LE(hi, 5);
  EXPECT_GE(j["chance_fraction"].get<double>(), 1.0 / 3 - 1e-12);
  EXPECT_LE(j["chance_fraction"].get<double>(), 1.0);
  EXPECT_GE(j["action_gap"].get<double>(), 0.0);
  EXPECT_LE(j["action_gap"].get<double>(), 100.0);
  EXPECT_GT(j["sim_steps"].get<std::int64_t>(), 0);
}

TEST(LearnabilityTest, BadConfigIsAnError) {
  World w;
  w.config.rollouts = 1;
  auto l = Measure(Reward(kConstant), w.env, w.mcts, 0, 3, w.config);
  ASSERT_FALSE(l.has_value());
  EXPECT_NE(l.error().message.find("learnability.rollouts"), std::string::npos);
}

// The documented rule (learner_order.h) on a fixed table: achievable (share >= 0.1)
// first, then smaller planner |d|, then the planner's order.
// What a job's work caps count (learnability_config.h) is an upper bound of what the
// measurement spends, and not a loose one.
TEST(LearnabilityTest, SimStepEstimateBoundsTheMeasurement) {
  World w;
  for (const char* source : {kHoldBonus, kConstant, "off_track ? -1 : 1 - abs(d)"}) {
    auto l = Measure(Reward(source), w.env, w.mcts, 0, 3, w.config);
    ASSERT_TRUE(l.has_value()) << l.error().message;
    const double estimate = LearnabilitySimSteps(w.config, w.mcts.iterations, w.mcts.depth, 3);
    EXPECT_GE(estimate, static_cast<double>(l->sim_steps)) << source;
    EXPECT_LE(estimate, 10.0 * static_cast<double>(l->sim_steps)) << source;
  }
  // Capped at the ranking's tracks, as Measure is.
  EXPECT_EQ(LearnabilitySimSteps(w.config, 200, 2, 1) * 3, LearnabilitySimSteps(w.config, 200, 2, 3));
}

// A job's stop flag is read before each candidate's measurement.
TEST(LearnabilityTest, AttachStopsBeforeTheNextCandidateOnceCancelled) {
  World w;
  mcts::RankConfig rc;
  rc.env = w.env;
  rc.env.max_steps = 20;
  rc.mcts = w.mcts;
  rc.tracks = 2;
  rc.threads = 1;
  rc.references = false;
  const std::vector<LearnabilityCandidate> learn = {{"hold", Reward(kHoldBonus)}, {"flat", Reward(kConstant)}};
  auto report = mcts::Rank({{"hold", learn[0].reward}, {"flat", learn[1].reward}}, rc);
  ASSERT_TRUE(report.has_value()) << report.error().message;
  std::atomic<bool> cancel{true};
  nlohmann::json stopped = mcts::ToJson(*report, false);
  const Status s = AttachLearnability(stopped, *report, learn, w.config, &cancel);
  ASSERT_FALSE(s.has_value());
  EXPECT_EQ(s.error().kind, ErrorKind::kCancelled);
  for (const auto& row : stopped.at("ranking")) EXPECT_FALSE(row.contains("learnability"));
  cancel = false;
  nlohmann::json done = mcts::ToJson(*report, false);
  ASSERT_TRUE(AttachLearnability(done, *report, learn, w.config, &cancel).has_value());
  for (const auto& row : done.at("ranking")) EXPECT_TRUE(row.contains("learnability")) << row.dump();
}

TEST(LearnerOrderTest, RuleGivesDocumentedOrder) {
  std::vector<LearnerRow> rows = {
      {"loose", 1.0, 0.40, 1},     // the planner's best on steps, but it drifts
      {"tight", 1.0, 0.05, 4},     // holds the centre line: first
      {"quitter", 0.05, 0.01, 5},  // not achievable (quits in the first tenth): last, whatever its |d|
      {"partial", 0.3, 0.10, 6},   // achievable though it leaves the lane at times
      {"tied_a", 1.0, 0.20, 3},    // equal |d|: the planner's order decides
      {"tied_b", 1.0, 0.20, 2},
  };
  EXPECT_EQ(PredictedLearnerOrder(rows),
            (std::vector<std::string>{"tight", "partial", "tied_b", "tied_a", "loose", "quitter"}));
}

}  // namespace
}  // namespace ra::learnability
