// The ladder study run as tasks — its MCTS episodes in shuffled chunks, its DQN agents
// trained in a shuffled order, every spec and result sent through JSON as workers do —
// merges into the same results.json as a single-process run, apart from the CPU times.
// And the study's config as a job reads it: defaults, round trip, field-named errors.
#include <algorithm>
#include <cstdlib>
#include <memory>
#include <random>

#include <gtest/gtest.h>

#include "experiments/ranking_agreement/ladder_study.h"
#include "experiments/ranking_agreement/training_tasks.h"
#include "reward/compiled_reward.h"
#include "tests/mcts/shuffled_tasks.h"

namespace ra::experiments {
namespace {

StudyReward Reward(const char* name, const char* source) {
  auto r = reward::Compile(source);
  EXPECT_TRUE(r) << source << ": " << r.error().message;
  return {name, name, std::make_shared<const reward::CompiledReward>(std::move(*r))};
}

std::vector<StudyReward> Rewards() {
  return {Reward("survival", "off_track ? 0 : 1"), Reward("centering", "off_track ? -100 : 1 - abs(d)"),
          Reward("leaving_pays", "off_track ? 100 : 0")};
}

LadderStudyArgs SmallStudy() {
  LadderStudyArgs a;
  a.speed_ladder = {mcts::LadderAxis::kSpeed, {10, 20}, true};
  a.budget_ladder = {mcts::LadderAxis::kIterations, {5, 10}, true};
  a.dqn_checkpoints = {1000, 2000};
  a.dqn_steps = 2000;
  a.budget_speed = 10;
  a.train_seeds = 2;
  a.tracks = 3;
  a.iterations = 10;
  a.max_steps = 60;
  a.bootstrap = 100;
  a.threads = 2;
  a.rollouts = {mcts::RolloutPolicy::kRandom, mcts::RolloutPolicy::kGreedy};
  return a;
}

// Everything but the CPU times, which differ between any two runs.
void StripTimings(nlohmann::json& j) {
  if (j.is_object()) {
    for (auto it = j.begin(); it != j.end();) {
      const std::string& k = it.key();
      if (k.ends_with("cpu_s") || k.ends_with("wall_s")) {
        it = j.erase(it);
      } else {
        StripTimings(*it);
        ++it;
      }
    }
  } else if (j.is_array()) {
    for (auto& v : j) StripTimings(v);
  }
}

std::string Comparable(const LadderStudy& s) {
  nlohmann::json j = LadderStudyJson(s);
  StripTimings(j);
  return j.dump();
}

// Trainings as workers run them: each unit's spec through JSON text, resolved by reward
// name, run in a shuffled order, its result back through JSON text.
TrainingExecutor ShuffledTrainings(const std::vector<StudyReward>& rewards, unsigned order_seed, int* runs) {
  return [=](const std::vector<TrainingUnit>& units,
             const std::function<void(int)>& done) -> Result<std::vector<TrainedAgent>> {
    std::vector<std::size_t> order(units.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::mt19937 rng(order_seed);
    std::shuffle(order.begin(), order.end(), rng);
    std::vector<std::string> wire(units.size());
    for (std::size_t i : order) {
      const std::string spec =
          ToJson(units[i], rewards[static_cast<std::size_t>(units[i].reward)].name).dump();
      auto named = TrainingUnitFromJson(nlohmann::json::parse(spec));
      if (!named) return std::unexpected(named.error());
      const auto it = std::find_if(rewards.begin(), rewards.end(),
                                   [&](const StudyReward& r) { return r.name == named->reward_name; });
      auto agent = RunTrainingUnit(*it, named->unit);
      if (!agent) return std::unexpected(agent.error());
      wire[i] = ToJson(*agent).dump();
      done(1);
      ++*runs;
    }
    std::vector<TrainedAgent> out;
    for (const std::string& w : wire) {
      auto agent = TrainedAgentFromJson(nlohmann::json::parse(w));
      if (!agent) return std::unexpected(agent.error());
      out.push_back(std::move(*agent));
    }
    return out;
  };
}

TEST(LadderStudyTasks, ShuffledTasksMergeIntoTheSingleProcessStudy) {
  const auto rewards = Rewards();
  const LadderStudyArgs a = SmallStudy();
  auto whole = RunLadderStudy(a, rewards);
  ASSERT_TRUE(whole) << whole.error().message;
  // 2 speed levels + 1 budget level not reused (2000 steps at 10 m/s is the speed ladder's).
  EXPECT_EQ(whole->level_train_cpu_s.size(), 3u);
  // Under the sanitizers (RA_SANITIZED, docs/build.md "CI") one shuffled order: each order
  // is a whole study more, the costliest sanitized unit test with both, and the code it
  // runs is the same; the Release pass checks the second order.
  std::vector<unsigned> seeds{1u, 2u};
  if (std::getenv("RA_SANITIZED") != nullptr) seeds.pop_back();
  for (unsigned seed : seeds) {
    int episode_tasks = 0, trainings = 0;
    LadderStudyExecutors ex;
    ex.episodes = mcts::ShuffledTasks(2, seed, &episode_tasks);
    ex.trainings = ShuffledTrainings(rewards, seed, &trainings);
    auto split = RunLadderStudy(a, rewards, {}, ex);
    ASSERT_TRUE(split) << split.error().message;
    EXPECT_EQ(trainings, 3 * 3 * 2);  // levels × rewards × seeds
    // 2 rollouts × 2 ladders × 2 levels × 3 rewards, 3 tracks in chunks of 2.
    EXPECT_EQ(episode_tasks, 2 * 2 * 2 * 3 * 2);
    EXPECT_EQ(Comparable(*split), Comparable(*whole)) << "order seed " << seed;
    EXPECT_GT(split->train_cpu_s, 0);
    EXPECT_GT(split->sides.front().speed_cpu_s, 0);
  }
}

TEST(LadderStudyTasks, AnAgentsOutcomeDependsOnlyOnItsUnit) {
  const auto rewards = Rewards();
  auto levels = StudyDqnLevels(SmallStudy());
  ASSERT_TRUE(levels);
  TrainingUnit u{1, levels->back().config, 5, 3};
  u.config.seed = 1;
  auto a = RunTrainingUnit(rewards[1], u);
  auto b = RunTrainingUnit(rewards[1], u);
  ASSERT_TRUE(a && b);
  EXPECT_EQ(a->steps, b->steps);
  EXPECT_EQ(a->abs_d, b->abs_d);
  EXPECT_EQ(a->env_steps, 1000);  // the budget level: 1000 steps at 10 m/s
  ASSERT_EQ(a->steps.size(), 3u);
  u.config.seed = 2;
  auto c = RunTrainingUnit(rewards[1], u);
  ASSERT_TRUE(c);
  EXPECT_NE(c->abs_d, a->abs_d) << "another training seed trains another agent";
}

TEST(LadderStudyTasks, WireFormsRoundTripAndRejectMalformedInput) {
  TrainedAgent a;
  a.steps = {60, 12, 0};
  a.abs_d = {0.1 + 0.2, std::nextafter(1.0, 2.0), std::nan("")};
  a.env_steps = 2000;
  a.train_cpu_s = 1.25;
  a.eval_cpu_s = HUGE_VAL;
  auto back = TrainedAgentFromJson(nlohmann::json::parse(ToJson(a).dump()));
  ASSERT_TRUE(back) << back.error().message;
  EXPECT_EQ(back->steps, a.steps);
  EXPECT_EQ(back->abs_d[0], a.abs_d[0]);
  EXPECT_EQ(back->abs_d[1], a.abs_d[1]);
  EXPECT_TRUE(std::isnan(back->abs_d[2]));
  EXPECT_EQ(back->eval_cpu_s, HUGE_VAL);
  EXPECT_EQ(back->env_steps, 2000);

  auto bad = TrainedAgentFromJson(nlohmann::json{{"steps", {1}}, {"abs_d", {1, 2}}, {"env_steps", 1},
                                                 {"train_cpu_s", 0}, {"eval_cpu_s", 0}});
  ASSERT_FALSE(bad);
  EXPECT_EQ(bad.error().code, "bad_trained_agent");
  EXPECT_FALSE(TrainedAgentFromJson(nlohmann::json::array()));

  auto levels = StudyDqnLevels(SmallStudy());
  ASSERT_TRUE(levels);
  TrainingUnit u{0, levels->front().config, 7, 4};
  u.config.seed = 3;
  auto named = TrainingUnitFromJson(nlohmann::json::parse(ToJson(u, "survival").dump()));
  ASSERT_TRUE(named) << named.error().message;
  EXPECT_EQ(named->reward_name, "survival");
  EXPECT_EQ(dqn::ToJson(named->unit.config).dump(), dqn::ToJson(u.config).dump());
  EXPECT_EQ(named->unit.eval_seed0, 7u);
  EXPECT_EQ(named->unit.eval_tracks, 4);
  EXPECT_FALSE(TrainingUnitFromJson(nlohmann::json{{"reward", "x"}}));
}

TEST(LadderStudyConfig, DefaultsRoundTripAndFieldNamedErrors) {
  auto a = LadderStudyArgsFromJson(nlohmann::json{{"speed_ladder", {{"axis", "speed"}, {"levels", {10, 30}}}}});
  ASSERT_TRUE(a) << a.error().message;
  EXPECT_EQ(a->budget_ladder.levels, (std::vector<double>{5, 10, 20, 50, 200}));
  EXPECT_EQ(a->dqn_checkpoints, (std::vector<std::int64_t>{25000, 50000, 100000, 200000}));
  EXPECT_EQ(a->variant, "steering");
  LadderStudyArgs b = SmallStudy();
  auto back = LadderStudyArgsFromJson(ToJson(b));
  ASSERT_TRUE(back) << back.error().message;
  EXPECT_EQ(ToJson(*back).dump(), ToJson(b).dump());

  const auto error = [](nlohmann::json j) {
    if (!j.contains("speed_ladder")) j["speed_ladder"] = {{"axis", "speed"}, {"levels", {10, 30}}};
    auto r = LadderStudyArgsFromJson(j);
    return r ? std::string("ok") : r.error().message;
  };
  EXPECT_EQ(error({{"train_seeds", 1}}), "train_seeds: must be in [2, 20], got 1");
  EXPECT_EQ(error({{"speed_ladder", {{"axis", "iterations"}, {"levels", {10, 30}}}}}),
            "speed_ladder.axis: must be \"speed\"");
  EXPECT_EQ(error({{"dqn_checkpoints", {5000, 2000}}}),
            "dqn_checkpoints: must be increasing training budgets >= 1000 steps");
  EXPECT_EQ(error({{"variant", "paper"}}), "variant: must be \"spec\" or \"steering\", got \"paper\"");
  EXPECT_EQ(error({{"rollouts", {"random", "random"}}}), "rollouts: lists \"random\" twice");
  EXPECT_EQ(error({{"tracks", {{"count", 1}}}}), "tracks.count: must be in [2, 10000], got 1");
  EXPECT_EQ(error({{"speeds", {10}}}), "speeds: unknown key");
  auto missing = LadderStudyArgsFromJson(nlohmann::json::object());
  ASSERT_FALSE(missing);
  EXPECT_EQ(missing.error().field, "speed_ladder");
}

}  // namespace
}  // namespace ra::experiments
