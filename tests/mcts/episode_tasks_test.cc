// A ranking run as tasks — its episodes cut into chunks, run in a shuffled order, their
// records sent through JSON as workers do — merges into the same report as a
// single-process run, for plain, adaptive and ladder rankings and with failing candidates.
#include "mcts/episode_tasks.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <random>

#include <gtest/gtest.h>

#include "mcts/ladder.h"
#include "mcts/rank.h"
#include "tests/mcts/shuffled_tasks.h"
#include "reward/compiled_reward.h"

namespace ra::mcts {
namespace {

std::shared_ptr<const reward::CompiledReward> Reward(const char* source) {
  auto r = reward::Compile(source);
  EXPECT_TRUE(r) << source << ": " << r.error().message;
  return std::make_shared<const reward::CompiledReward>(std::move(*r));
}

RankConfig SmallConfig(int tracks) {
  RankConfig c;
  c.env.max_steps = 120;
  c.mcts.iterations = 30;
  c.tracks = tracks;
  c.threads = 2;
  return c;
}

std::vector<Candidate> Candidates() {
  return {{"leaving_pays", Reward("off_track ? 100 : 0")},
          {"survival", Reward("off_track ? 0 : 1")},
          {"centering", Reward("off_track ? -100 : 1 - abs(d)")},
          {"nan_off_center", Reward("abs(d) > 0.4 ? 0/0 : 1 - abs(d)")}};
}

// Timings differ between any two runs; everything else must not.
void StripTimings(nlohmann::json& j) {
  if (j.is_object()) {
    j.erase("wall_s");
    j.erase("candidate_cpu_s");
    for (auto& [key, value] : j.items()) StripTimings(value);
  } else if (j.is_array()) {
    for (auto& value : j) StripTimings(value);
  }
}

std::string Comparable(const RankReport& report) {
  nlohmann::json j = ToJson(report, true);
  StripTimings(j);
  return j.dump();
}

TEST(EpisodeTasks, RecordsRoundTripThroughJsonExactlyWithNonFiniteNumbers) {
  EpisodeRecord a;
  a.ran = true;
  a.result.seed = 7;
  a.result.steps = 41;
  a.result.steps_taken = 42;
  a.result.off_track = true;
  a.result.total_reward = 0.1 + 0.2;  // not representable in few digits
  a.result.mean_abs_d = std::nextafter(1.0, 2.0);
  a.result.mean_abs_psi = 1e-300;
  a.result.sim_steps = 123456789012;
  a.wall_s = 0.5;
  a.cpu_s = 0.25;
  NonFiniteReward f;
  f.decision_step = 3;
  f.step = 5;
  f.reward = -std::numeric_limits<double>::infinity();
  f.what = "reward is -inf";
  f.vars.values[0] = std::nan("");
  f.vars.values[1] = 2.5;
  a.failure = f;
  EpisodeRecord skipped;  // ran = false
  const std::string text = EpisodeRecordsToJson({a, skipped}).dump();
  auto back = EpisodeRecordsFromJson(nlohmann::json::parse(text));
  ASSERT_TRUE(back) << back.error().message;
  ASSERT_EQ(back->size(), 2u);
  const EpisodeRecord& b = (*back)[0];
  EXPECT_TRUE(b.ran);
  EXPECT_FALSE((*back)[1].ran);
  EXPECT_EQ(b.result.seed, 7u);
  EXPECT_EQ(b.result.steps, 41);
  EXPECT_EQ(b.result.steps_taken, 42);
  EXPECT_TRUE(b.result.off_track);
  EXPECT_EQ(b.result.total_reward, 0.1 + 0.2);
  EXPECT_EQ(b.result.mean_abs_d, std::nextafter(1.0, 2.0));
  EXPECT_EQ(b.result.mean_abs_psi, 1e-300);
  EXPECT_EQ(b.result.sim_steps, 123456789012);
  ASSERT_TRUE(b.failure.has_value());
  EXPECT_EQ(b.failure->reward, -std::numeric_limits<double>::infinity());
  EXPECT_TRUE(std::isnan(b.failure->vars.values[0]));
  EXPECT_EQ(b.failure->vars.values[1], 2.5);
  EXPECT_EQ(b.failure->what, "reward is -inf");
  EXPECT_EQ(EpisodeRecordsToJson(*back).dump(), text);
  EXPECT_FALSE(EpisodeRecordsFromJson(nlohmann::json::parse(R"([{"ran":true}])")));
  EXPECT_FALSE(EpisodeRecordsFromJson(nlohmann::json::parse(R"({"ran":true})")));
}

TEST(EpisodeTasks, ShuffledTaskOrdersMergeIntoTheSingleProcessReport) {
  const RankConfig config = SmallConfig(7);
  auto single = Rank(Candidates(), config);
  ASSERT_TRUE(single) << single.error().message;
  ASSERT_EQ(single->failed.size(), 1u);  // the nan candidate is reported, not ranked
  const std::string expected = Comparable(*single);
  for (int chunk : {1, 3, 7}) {
    for (unsigned seed : {1u, 2u, 3u}) {
      int tasks = 0;
      auto split = Rank(Candidates(), config, {}, {}, ShuffledTasks(chunk, seed, &tasks));
      ASSERT_TRUE(split) << split.error().message;
      EXPECT_GT(tasks, 1);
      EXPECT_EQ(Comparable(*split), expected) << "chunk " << chunk << " order " << seed;
    }
  }
}

TEST(EpisodeTasks, AdaptiveAndLadderRankingsMergeTheSameWay) {
  RankConfig adaptive = SmallConfig(12);
  adaptive.adaptive = true;
  adaptive.adaptive_round = 4;
  adaptive.adaptive_verify = true;
  RankConfig ladder = SmallConfig(5);
  ladder.ladder = LadderConfig{};
  ladder.ladder->axis = LadderAxis::kSpeed;
  ladder.ladder->levels = {10, 25, 40};
  for (const RankConfig& config : {adaptive, ladder}) {
    auto single = Rank(Candidates(), config);
    ASSERT_TRUE(single) << single.error().message;
    int tasks = 0;
    auto split = Rank(Candidates(), config, {}, {}, ShuffledTasks(2, 9, &tasks));
    ASSERT_TRUE(split) << split.error().message;
    EXPECT_GT(tasks, 3);
    EXPECT_EQ(Comparable(*split), Comparable(*single));
  }
}

TEST(EpisodeTasks, AnExecutorErrorEndsTheRankingWithIt) {
  EpisodeExecutor broken = [](const std::vector<Candidate>&, const RankConfig&, const std::vector<EpisodeRange>&,
                              const std::function<void(int)>&) -> Result<std::vector<std::vector<EpisodeRecord>>> {
    return MakeError(ErrorKind::kInternal, "task_crashed", "a task's worker was lost 3 times");
  };
  auto r = Rank(Candidates(), SmallConfig(3), {}, {}, broken);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, "task_crashed");
}

}  // namespace
}  // namespace ra::mcts
