#include "mcts/ladder.h"

#include <memory>

#include <gtest/gtest.h>

#include "reward/compiled_reward.h"

namespace ra::mcts {
namespace {

std::shared_ptr<const reward::CompiledReward> Reward(const char* source) {
  auto r = reward::Compile(source);
  EXPECT_TRUE(r) << source << ": " << r.error().message;
  return std::make_shared<const reward::CompiledReward>(std::move(*r));
}

std::vector<Candidate> Constructed() {
  return {{"leaving_pays", Reward("off_track ? 100 : 0")},
          {"survival", Reward("off_track ? 0 : 1")},
          {"centering", Reward("off_track ? -100 : 1 - abs(d)")}};
}

RankConfig SmallLadder(std::vector<double> speeds, bool early_stop = true) {
  RankConfig c;
  c.env.max_steps = 120;
  c.mcts.iterations = 30;
  c.tracks = 6;
  c.threads = 2;
  c.references = false;
  c.ladder = LadderConfig{LadderAxis::kSpeed, std::move(speeds), early_stop};
  return c;
}

nlohmann::json WithoutTimes(nlohmann::json j) {
  j.erase("wall_s");
  j.erase("candidate_cpu_s");
  for (auto& row : j["ranking"]) row.erase("wall_s");
  for (auto& c : j["ladder"]["candidates"]) {
    for (auto& row : c["levels"]) row.erase("wall_s");
  }
  return j;
}

TEST(Ladder, ConstructedRewardsOrderAsExpectedOnTheSameSeedsAtEveryLevel) {
  const RankConfig config = SmallLadder({10, 20, 30});
  auto report = Rank(Constructed(), config);
  ASSERT_TRUE(report) << report.error().message;
  ASSERT_NE(report->ladder, nullptr);
  const LadderReport& ladder = *report->ladder;
  ASSERT_EQ(ladder.candidates.size(), 3u);
  EXPECT_EQ(ladder.candidates[0].name, "centering");
  EXPECT_EQ(ladder.candidates[1].name, "survival");
  EXPECT_EQ(ladder.candidates[2].name, "leaving_pays");
  // Paying for leaving fails the easiest level clearly: it is not run at harder ones.
  const LadderCandidate& leaver = ladder.candidates[2];
  EXPECT_EQ(leaver.stopped_after, 10.0);
  EXPECT_FALSE(leaver.levels[1].has_value());
  EXPECT_TRUE(leaver.auc_is_upper_bound);
  EXPECT_FALSE(leaver.hardest_passed.has_value());
  EXPECT_LT(leaver.auc, 0.5);
  EXPECT_TRUE(ladder.separated_from_next[1]);  // survival vs leaving_pays
  EXPECT_EQ(ladder.candidates[0].hardest_passed, 30.0);
  EXPECT_GE(ladder.candidates[0].auc_ci95.hi, ladder.candidates[0].auc);
  EXPECT_LE(ladder.candidates[0].auc_ci95.lo, ladder.candidates[0].auc);
  EXPECT_EQ(ladder.episodes_full_grid, 3 * 3 * 6);
  EXPECT_EQ(ladder.episodes_run, 3 * 6 + 2 * 2 * 6);
  // Every level ran the same seeds, 0..5, for every candidate it ran.
  for (const auto& level : ladder.levels) {
    ASSERT_TRUE(level.has_value());
    for (const RankedRow& row : level->ranking) {
      EXPECT_EQ(row.stats.seeds, (std::vector<std::uint64_t>{0, 1, 2, 3, 4, 5})) << row.stats.name;
    }
  }
  // The usual fields are the easiest level's ranking; the config keeps the ladder.
  EXPECT_EQ(report->ranking.size(), 3u);
  EXPECT_EQ(report->config.ladder->levels.size(), 3u);
  const nlohmann::json j = ToJson(*report);
  EXPECT_EQ(j["ladder"]["axis"], "speed");
  EXPECT_EQ(j["ladder"]["order"], (nlohmann::json{"centering", "survival", "leaving_pays"}));
  EXPECT_EQ(j["ladder"]["candidates"][2]["levels"][2]["skipped"], true);
  EXPECT_EQ(j["ladder"]["candidates"][0]["levels"][1]["level"], 20.0);
}

TEST(Ladder, EarlyStopNeverChangesTheOrderOfTheFullGrid) {
  auto early = Rank(Constructed(), SmallLadder({10, 20, 30}, true));
  auto full = Rank(Constructed(), SmallLadder({10, 20, 30}, false));
  ASSERT_TRUE(early && full);
  const auto order = [](const RankReport& r) {
    std::vector<std::string> names;
    for (const auto& c : r.ladder->candidates) names.push_back(c.name);
    return names;
  };
  EXPECT_EQ(order(*early), order(*full));
  EXPECT_LT(early->ladder->episodes_run, full->ladder->episodes_run);
  EXPECT_EQ(full->ladder->episodes_run, full->ladder->episodes_full_grid);
  EXPECT_LT(early->ladder->sim_steps, full->ladder->sim_steps);
}

TEST(Ladder, OneAndTwoThreadsGiveIdenticalJson) {
  RankConfig c = SmallLadder({10, 25});
  c.threads = 1;
  auto one = Rank(Constructed(), c);
  c.threads = 2;
  auto two = Rank(Constructed(), c);
  ASSERT_TRUE(one && two);
  EXPECT_EQ(WithoutTimes(ToJson(*one, true)).dump(), WithoutTimes(ToJson(*two, true)).dump());
}

TEST(Ladder, IterationsAndLaneWidthAxesSetTheirField) {
  RankConfig base = SmallLadder({10, 20});
  base.ladder = LadderConfig{LadderAxis::kIterations, {5, 40}, true};
  EXPECT_EQ(LevelConfig(base, 5).mcts.iterations, 5);
  EXPECT_FALSE(LevelConfig(base, 5).ladder.has_value());
  EXPECT_EQ(base.ladder->DifficultyOrder(), (std::vector<int>{1, 0}));  // 40 iterations is easier
  auto report = Rank({{"centering", Reward("off_track ? -100 : 1 - abs(d)")}}, base);
  ASSERT_TRUE(report) << report.error().message;
  EXPECT_EQ(report->ladder->levels[0]->config.mcts.iterations, 5);
  EXPECT_EQ(report->config.mcts.iterations, 30);
  base.ladder = LadderConfig{LadderAxis::kLaneHalfWidth, {1.5, 0.5}, true};
  EXPECT_EQ(LevelConfig(base, 0.5).env.lane_half_width, 0.5);
  EXPECT_EQ(base.ladder->DifficultyOrder(), (std::vector<int>{0, 1}));
}

TEST(Ladder, BadLaddersAreFieldErrors) {
  const auto field = [](std::string_view text) {
    auto r = ParseLadder(text);
    return r ? std::string("ok") : r.error().field;
  };
  EXPECT_EQ(field("speed=10,20,30"), "ok");
  EXPECT_EQ(field("speed=10"), "ladder.levels");            // one level
  EXPECT_EQ(field("velocity=10,20"), "ladder.axis");        // unknown axis
  EXPECT_EQ(field("speed=30,20,10"), "ladder.levels");      // unsorted
  EXPECT_EQ(field("speed=0,10"), "ladder.levels");          // non-positive
  EXPECT_EQ(field("speed=-5,10"), "ladder.levels");
  EXPECT_EQ(field("speed=1,2,3,4,5,6,7,8,9"), "ladder.levels");  // over the cap of 8
  EXPECT_EQ(field("speed=10,x"), "ladder.levels");
  EXPECT_EQ(field("speed"), "ladder");
  EXPECT_EQ(field("iterations=5,10.5"), "ladder.levels");   // whole numbers
  EXPECT_EQ(field("iterations=200,5"), "ladder.levels");
  EXPECT_EQ(field("lane_half_width=0.5,1.0"), "ladder.levels");  // must narrow
  EXPECT_EQ(field("lane_half_width=1.5,1,0.75,0.5"), "ok");
  auto msg = ParseLadder("speed=1,2,3,4,5,6,7,8,9");
  EXPECT_NE(msg.error().message.find("2 to 8"), std::string::npos);
  // JSON form, through the rank config as jobs send it.
  auto ok = RankConfigFromJson({{"ladder", {{"axis", "speed"}, {"levels", {10, 30}}}}});
  ASSERT_TRUE(ok) << ok.error().message;
  EXPECT_EQ(ToJson(*ok)["ladder"]["levels"], (nlohmann::json{10.0, 30.0}));
  auto back = RankConfigFromJson(ToJson(*ok));
  ASSERT_TRUE(back);
  EXPECT_EQ(ToJson(*back), ToJson(*ok));
  auto unknown = RankConfigFromJson({{"ladder", {{"axis", "speed"}, {"levels", {10, 30}}, {"step", 1}}}});
  ASSERT_FALSE(unknown);
  EXPECT_EQ(unknown.error().field, "ladder.step");
  auto missing = RankConfigFromJson({{"ladder", {{"levels", {10, 30}}}}});
  ASSERT_FALSE(missing);
  EXPECT_EQ(missing.error().field, "ladder.axis");
  auto strings = RankConfigFromJson({{"ladder", {{"axis", "speed"}, {"levels", {"10", "30"}}}}});
  ASSERT_FALSE(strings);
  EXPECT_EQ(strings.error().field, "ladder.levels");
  // A level the simulator refuses is named with its value.
  auto absurd = RankConfigFromJson({{"ladder", {{"axis", "speed"}, {"levels", {10, 1e9}}}}});
  ASSERT_FALSE(absurd);
  EXPECT_EQ(absurd.error().field, "ladder.levels");
}

TEST(Ladder, NonFiniteCandidateIsFailedAndLeftOutOfTheOrder) {
  std::vector<Candidate> candidates = Constructed();
  candidates.push_back({"broken", Reward("0/0")});
  auto report = Rank(candidates, SmallLadder({10, 20}));
  ASSERT_TRUE(report) << report.error().message;
  ASSERT_EQ(report->failed.size(), 1u);
  EXPECT_EQ(report->failed[0].name, "broken");
  EXPECT_EQ(report->ladder->candidates.size(), 3u);
}

}  // namespace
}  // namespace ra::mcts
