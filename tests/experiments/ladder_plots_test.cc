// The ladder study's plots from a hand-made results.json: one ladder SVG per rollout
// policy with the MCTS and DQN lines, budget.svg when the DQN budget side is there, and
// the DQN means of an older run recovered from its results.md tables.
#include "experiments/ranking_agreement/ladder_plots.h"

#include <algorithm>

#include <gtest/gtest.h>

namespace ra::experiments {
namespace {

nlohmann::json Candidate(const std::string& name, std::vector<double> means) {
  nlohmann::json levels = nlohmann::json::array();
  for (double m : means) levels.push_back({{"mean_steps", m}, {"ci95", {m - 5, m + 5}}});
  return {{"name", name}, {"levels", levels}};
}

nlohmann::json Results() {
  nlohmann::json ladder = {{"axis", "speed"}, {"levels", {10, 30}},
                           {"candidates", {Candidate("r2", {100, 50}), Candidate("r1", {90, 80})}}};
  nlohmann::json budget = {{"axis", "iterations"}, {"levels", {5, 10}},
                           {"candidates", {Candidate("r1", {10, 20}), Candidate("r2", {30, 40})}}};
  return {{"config", {{"specs", {"x/r1.rwd", "y/r2.rwd"}}, {"max_steps", 100}, {"dqn_variant", "steering"},
                      {"speed_ladder", {{"levels", {10, 30}}}}, {"dqn_checkpoints", {1000, 2000}},
                      {"budget_speed", 10}, {"mcts", {{"rollout", "random"}}}}},
          {"speed_ladder", {{"mcts_ladder", ladder}}},
          {"budget_ladder", {{"mcts_ladder", budget}}},
          {"rollouts", {{"random", {{"speed_ladder", ladder}, {"areas", {{"tau_orders", 1.0}}}}},
                        {"hold", {{"speed_ladder", ladder}}}}}};
}

const char* kMarkdown = R"(# Ranking agreement across difficulty ladders

## Speed ladder

Mean steps (mean |d|, m) per reward and speed (m/s):

| reward | MCTS 10 | MCTS 30 | DQN 10 | DQN 30 |
|---|---|---|---|---|
| r1 | 90 (0.049) | 80 (0.1) | 70 (0.030) | 60 (0.116) |
| r2 | 100 (0.059) | 50 (0.1) | 40 (0.030) | 30 (0.116) |

## Planning budget against learning speed

| reward | K 5 | K 10 |
|---|---|---|
| r1 | 10 (0.1) | 20 (0.1) |

| reward | DQN 1k | DQN 2k |
|---|---|---|
| r1 | 11 (0.1) | 22 (0.1) |
| r2 | 33 (0.1) | 44 (0.1) |

## Rollout policies
)";

TEST(LadderPlots, OneLadderPerRolloutAndTheBudgetPlotWhenTheDqnSideIsThere) {
  nlohmann::json results = Results();
  auto plain = LadderStudyPlots(results);
  ASSERT_TRUE(plain) << plain.error().message;
  ASSERT_EQ(plain->size(), 2u);  // no DQN budget side: no budget.svg
  EXPECT_EQ((*plain)[0].name, "ladder_hold.svg");
  EXPECT_EQ((*plain)[1].name, "ladder_random.svg");
  EXPECT_EQ((*plain)[1].svg.find("(DQN)"), std::string::npos);

  AddDqnFromMarkdown(results, kMarkdown);
  const auto& dqn = results["speed_ladder"]["dqn"];
  ASSERT_EQ(dqn["candidates"].size(), 2u);
  EXPECT_EQ(dqn["candidates"][1]["name"], "r2");
  EXPECT_EQ(dqn["candidates"][1]["levels"][1]["mean_steps"], 30.0);
  EXPECT_EQ(dqn["candidates"][1]["levels"][1]["level"], 30);
  EXPECT_EQ(results["budget_ladder"]["dqn"]["candidates"][0]["levels"][1]["mean_steps"], 22.0);
  EXPECT_TRUE(results["budget_ladder"]["dqn"]["source"].is_string());

  auto plots = LadderStudyPlots(results);
  ASSERT_TRUE(plots) << plots.error().message;
  ASSERT_EQ(plots->size(), 3u);
  EXPECT_EQ((*plots)[2].name, "budget.svg");
  const std::string& random = (*plots)[1].svg;
  EXPECT_NE(random.find("data-series=\"r1 (MCTS)\""), std::string::npos);
  EXPECT_NE(random.find("data-series=\"r2 (DQN)\""), std::string::npos);
  EXPECT_NE(random.find("+1.00"), std::string::npos);  // τ on the areas in the subtitle
  EXPECT_NE((*plots)[2].svg.find("training steps"), std::string::npos);
}

TEST(LadderPlots, OtherJsonIsAnError) {
  EXPECT_FALSE(LadderStudyPlots(nlohmann::json::object()));
  EXPECT_FALSE(LadderStudyPlots(nlohmann::json{{"rollouts", {{"random", {{"speed_ladder", 3}}}}}}));
}

}  // namespace
}  // namespace ra::experiments
