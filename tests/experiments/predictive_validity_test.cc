// The predictive-validity study on a tiny config (2 rewards, 1 seed, 2000 training
// steps): results.json carries the documented fields with values in their ranges, the
// same seeds give the same numbers at 1 and 2 threads, and re-scoring the written
// results.json reproduces it.
#include <cmath>
#include <memory>

#include <gtest/gtest.h>

#include "experiments/predictive_validity/predictive_study.h"
#include "experiments/ranking_agreement/training_tasks.h"
#include "reward/compiled_reward.h"

namespace ra::experiments {
namespace {

StudyReward PvReward(const char* name, const char* source) {
  auto r = reward::Compile(source);
  EXPECT_TRUE(r) << source << ": " << r.error().message;
  return {name, name, std::make_shared<const reward::CompiledReward>(std::move(*r))};
}

std::vector<StudyReward> PvRewards() {
  return {PvReward("centering", "off_track ? -100 : 1 - abs(d)"), PvReward("leaving_pays", "off_track ? 100 : 0")};
}

PredictiveArgs Tiny(int threads) {
  PredictiveArgs a;
  a.specs = {"centering.rwd", "leaving_pays.rwd"};
  a.speeds = {10, 20};
  a.tracks = 2;
  a.dqn_steps = 2000;
  a.train_seeds = 1;
  a.paper_speed = 10;
  a.iterations = 10;
  a.depth = 10;
  a.max_steps = 40;
  a.bootstrap = 100;
  a.threads = threads;
  a.learnability.tracks = 2;
  a.learnability.planner_states = 2;
  a.learnability.random_states = 2;
  a.learnability.prefix_steps = 8;
  a.learnability.rollouts = 2;
  a.learnability.max_k = 2;
  a.learnability.bootstrap_resamples = 100;
  return a;
}

void StripCpu(nlohmann::json& j) {
  if (j.is_object()) {
    for (auto it = j.begin(); it != j.end();) {
      if (it.key().ends_with("cpu_s")) {
        it = j.erase(it);
      } else {
        StripCpu(*it);
        ++it;
      }
    }
  } else if (j.is_array()) {
    for (auto& v : j) StripCpu(v);
  }
}

bool InOrNull(const nlohmann::json& x, double lo, double hi) {
  return x.is_null() || (x.is_number() && x.get<double>() >= lo && x.get<double>() <= hi);
}

TEST(PredictiveValidity, TinyStudyWritesTheDocumentedFieldsInRange) {
  const auto rewards = PvRewards();
  auto raw = RunPredictiveStudy(Tiny(2), rewards);
  ASSERT_TRUE(raw) << raw.error().message;
  const nlohmann::json j = PredictiveJson(*raw, ScorePredictive(*raw));
  EXPECT_EQ(j.at("study"), "predictive-validity");
  EXPECT_EQ(j.at("rewards"), (std::vector<std::string>{"centering", "leaving_pays"}));
  // The planner is pinned in the results, so they reproduce whatever the defaults become.
  const nlohmann::json& planner = j.at("config").at("planner");
  EXPECT_EQ(planner.at("iterations"), 10);
  EXPECT_EQ(planner.at("depth"), 10);
  EXPECT_EQ(planner.at("rollout"), "random");
  EXPECT_EQ(planner.at("decision_budget"), "fixed");
  EXPECT_EQ(j.at("config").at("probe_step"), 1000);
  ASSERT_EQ(j.at("raw").size(), 2u);
  for (const auto& level : j.at("raw")) {
    for (const auto& r : level.at("rewards")) {
      EXPECT_TRUE(InOrNull(r.at("planner_steps"), 0, 40)) << r;
      EXPECT_GE(r.at("effective_horizon").get<int>(), 1);
      EXPECT_LE(r.at("effective_horizon").get<int>(), 3);
      EXPECT_TRUE(InOrNull(r.at("greedy_fraction_1"), 0, 1)) << r;
      ASSERT_EQ(r.at("dqn_steps").size(), 1u);
      ASSERT_EQ(r.at("probe_steps").size(), 1u);
      EXPECT_TRUE(InOrNull(r.at("dqn_steps")[0], 0, 40)) << r;
      EXPECT_TRUE(InOrNull(r.at("probe_steps")[0], 0, 40)) << r;
      EXPECT_GT(r.at("train_cpu_s").get<double>(), 0);
      EXPECT_GT(r.at("probe_cpu_s").get<double>(), 0);
      EXPECT_LT(r.at("probe_cpu_s").get<double>(), r.at("train_cpu_s").get<double>());
      EXPECT_EQ(r.at("paper_steps").size(), level.at("speed") == 10 ? 1u : 0u);
    }
  }
  // Two levels, the paper agent's level, the areas.
  ASSERT_EQ(j.at("columns").size(), 4u);
  EXPECT_EQ(j.at("columns")[3].at("label"), "areas");
  for (const auto& c : j.at("columns")) {
    ASSERT_EQ(c.at("predicted_learner_order").size(), 2u);
    for (const std::string& p : PredictorNames()) {
      const auto& x = c.at("predictors").at(p);
      EXPECT_TRUE(InOrNull(x.at("tau"), -1, 1)) << p;
      EXPECT_TRUE(InOrNull(x.at("rho"), -1, 1)) << p;
      EXPECT_TRUE(InOrNull(x.at("tau_ci95")[0], -1, 1)) << p;
      EXPECT_TRUE(InOrNull(x.at("tau_ci95")[1], -1, 1)) << p;
      EXPECT_GE(x.at("cpu_s").get<double>(), 0) << p;
      EXPECT_EQ(x.at("scores").size(), 2u) << p;
    }
  }
  // The cheap predictors cost less than the training they stand in for.
  const auto& areas = j.at("columns")[3];
  EXPECT_LT(areas.at("predictors").at("probe").at("cpu_s").get<double>(), areas.at("trained_cpu_s").get<double>());
}

TEST(PredictiveValidity, SameNumbersAtAnyThreadCountAndWhenRescored) {
  const auto rewards = PvRewards();
  auto one = RunPredictiveStudy(Tiny(1), rewards);
  auto two = RunPredictiveStudy(Tiny(2), rewards);
  ASSERT_TRUE(one && two);
  nlohmann::json a = PredictiveJson(*one, ScorePredictive(*one));
  nlohmann::json b = PredictiveJson(*two, ScorePredictive(*two));
  auto back = PredictiveRawFromJson(b);
  ASSERT_TRUE(back) << back.error().message;
  back->args.threads = 2;
  nlohmann::json c = PredictiveJson(*back, ScorePredictive(*back));
  EXPECT_EQ(c, b);  // re-scoring reads back every number it wrote
  StripCpu(a);
  StripCpu(b);
  EXPECT_EQ(a, b);
}

TEST(PredictiveValidity, RejectsConfigsItCannotScore) {
  PredictiveArgs a = Tiny(1);
  a.speeds = {10};
  EXPECT_EQ(ValidatePredictive(a).error().field, "speeds");
  a = Tiny(1);
  a.paper_speed = 15;
  EXPECT_EQ(ValidatePredictive(a).error().field, "paper_speed");
  a = Tiny(1);
  a.dqn_steps = 1500;
  EXPECT_EQ(ValidatePredictive(a).error().field, "dqn_steps");
}

// Another planner setting against the same agents: the agents are copied, not trained,
// and only from a run that trained exactly what this one would.
TEST(PredictiveValidity, AgentsFromAnEarlierRunAreReusedOnlyWhenTheyMatch) {
  const auto rewards = PvRewards();
  auto first = RunPredictiveStudy(Tiny(2), rewards);
  ASSERT_TRUE(first) << first.error().message;
  PredictiveArgs deeper = Tiny(2);
  deeper.depth = 20;
  deeper.agents_from = "first/results.json";
  auto second = RunPredictiveStudy(deeper, rewards, {}, &*first);
  ASSERT_TRUE(second) << second.error().message;
  for (std::size_t l = 0; l < first->levels.size(); ++l) {
    for (std::size_t r = 0; r < rewards.size(); ++r) {
      EXPECT_EQ(second->levels[l][r].dqn_steps, first->levels[l][r].dqn_steps);
      EXPECT_EQ(second->levels[l][r].probe_steps, first->levels[l][r].probe_steps);
      EXPECT_EQ(second->levels[l][r].paper_steps, first->levels[l][r].paper_steps);
    }
  }
  EXPECT_EQ(PredictiveJson(*second, ScorePredictive(*second)).at("config").at("planner").at("depth"), 20);
  PredictiveArgs other = deeper;
  other.tracks = 3;
  auto mismatch = RunPredictiveStudy(other, rewards, {}, &*first);
  ASSERT_FALSE(mismatch);
  EXPECT_EQ(mismatch.error().field, "agents_from");
}

// A unit's probe crosses the wire like the rest of it (workers train the study's agents).
TEST(PredictiveValidity, TheProbeRoundTripsThroughTheWireForms) {
  TrainingUnit unit;
  unit.config.steps = 4000;
  unit.eval_tracks = 2;
  unit.probe_at = 1000;
  auto back = TrainingUnitFromJson(ToJson(unit, "centering"));
  ASSERT_TRUE(back) << back.error().message;
  EXPECT_EQ(back->unit.probe_at, 1000);
  unit.probe_at = 5000;  // past the training's end
  EXPECT_FALSE(TrainingUnitFromJson(ToJson(unit, "centering")));
  TrainedAgent agent;
  agent.steps = {40, 12};
  agent.abs_d = {0.1, 0.5};
  agent.probe_steps = {3, 4};
  agent.probe_abs_d = {1.25, 1.5};
  agent.probe_cpu_s = 0.125;
  auto agent_back = TrainedAgentFromJson(ToJson(agent));
  ASSERT_TRUE(agent_back) << agent_back.error().message;
  EXPECT_EQ(agent_back->probe_steps, agent.probe_steps);
  EXPECT_EQ(agent_back->probe_abs_d, agent.probe_abs_d);
  EXPECT_EQ(agent_back->probe_cpu_s, 0.125);
}

}  // namespace
}  // namespace ra::experiments
