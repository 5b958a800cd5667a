// The renderers on what the engines really produce: a tiny MCTS ranking of two paper
// rewards, their traces on one seed and a captured search tree.
#include <fstream>
#include <memory>
#include <sstream>

#include <gtest/gtest.h>

#include "baselines/reference_policies.h"
#include "mcts/mcts_policy.h"
#include "mcts/rank.h"
#include "plots/ladder_svg.h"
#include "plots/ranking_svg.h"
#include "plots/trajectories_svg.h"
#include "plots/tree_svg.h"
#include "reward/compiled_reward.h"
#include "sim/episode.h"
#include "tests/plots/svg_check.h"

namespace ra::plots {
namespace {

std::shared_ptr<const reward::RewardFn> Load(const std::string& file) {
  std::ifstream in(std::string(RA_SOURCE_DIR) + "/reward/specs/" + file);
  std::stringstream text;
  text << in.rdbuf();
  auto compiled = reward::Compile(text.str());
  if (!compiled) {
    ADD_FAILURE() << file << ": " << compiled.error().message;
    return nullptr;
  }
  return std::make_shared<reward::CompiledReward>(std::move(*compiled));
}

mcts::RankConfig TinyConfig() {
  mcts::RankConfig config;
  config.env.max_steps = 60;
  config.mcts.iterations = 12;
  config.mcts.depth = 10;
  config.tracks = 2;
  config.threads = 1;
  return config;
}

TEST(RealData, RankingOfTwoPaperRewards) {
  const std::vector<mcts::Candidate> candidates = {{"paper_r3", Load("paper_r3.rwd")},
                                                   {"paper_r4", Load("paper_r4.rwd")}};
  auto report = mcts::Rank(candidates, TinyConfig(), {}, baselines::StandardReferences());
  ASSERT_TRUE(report) << report.error().message;
  auto svg = RankingSvg(mcts::ToJson(*report));
  ASSERT_TRUE(svg);
  const auto doc = testing::ParseSvg(*svg);
  ASSERT_TRUE(doc.well_formed) << doc.error;
  EXPECT_EQ(doc.series, (std::vector<std::string>{"mean steps", "hold", "pure-pursuit"}));
  EXPECT_EQ(doc.classes.at("bar"), 2);
}

// A real speed ladder: a paper reward against one that pays for leaving, which clearly
// fails the easy level (0 of 4 tracks: Wilson upper bound < 0.5) and skips the hard one.
TEST(RealData, SpeedLadderWithAnEarlyStop) {
  auto leaving = reward::Compile("off_track ? 100 : 0");
  ASSERT_TRUE(leaving);
  const std::vector<mcts::Candidate> candidates = {
      {"paper_r4", Load("paper_r4.rwd")},
      {"leaving_pays", std::make_shared<reward::CompiledReward>(std::move(*leaving))}};
  mcts::RankConfig config = TinyConfig();
  config.env.max_steps = 40;
  config.mcts.iterations = 8;
  config.tracks = 4;
  config.references = false;
  config.ladder = mcts::LadderConfig{mcts::LadderAxis::kSpeed, {10, 40}, true};
  auto report = mcts::Rank(candidates, config);
  ASSERT_TRUE(report) << report.error().message;
  const nlohmann::json j = mcts::ToJson(*report);
  auto svg = LadderSvg(j);
  ASSERT_TRUE(svg) << svg.error().message;
  const auto doc = testing::ParseSvg(*svg);
  ASSERT_TRUE(doc.well_formed) << doc.error;
  EXPECT_EQ(doc.series, (std::vector<std::string>{"leaving_pays", "paper_r4"}));
  EXPECT_EQ(doc.classes.at("point"), 3);
  EXPECT_EQ(doc.classes.at("skipped"), 1);
  EXPECT_EQ(doc.classes.at("ceiling"), 1);
}

TEST(RealData, TracesAndTreeOfOneSeed) {
  const mcts::RankConfig config = TinyConfig();
  TrajectoryPlot plot;
  plot.lane_half_width = config.env.lane_half_width;
  std::optional<nlohmann::json> tree;
  std::shared_ptr<const sim::Track> track;
  for (const char* name : {"paper_r1", "paper_r5"}) {
    sim::LaneEnv env = sim::LaneEnv::ForSeed(0, config.env, Load(std::string(name) + ".rwd"));
    mcts::MctsPolicy policy(config.mcts, 5);
    const sim::EpisodeResult r = sim::RunEpisode(env, policy, {.record_trace = true});
    plot.paths.push_back(PathFromTrace(name, r.trace));
    if (!tree) tree = policy.captured_tree();
    track = env.shared_track();
  }
  const auto traj = testing::ParseSvg(TrajectoriesSvg(*track, plot));
  ASSERT_TRUE(traj.well_formed) << traj.error;
  EXPECT_EQ(traj.series, (std::vector<std::string>{"paper_r1", "paper_r5"}));
  ASSERT_TRUE(tree.has_value());
  auto svg = TreeSvg(*tree, "paper_r1 · seed 0");
  ASSERT_TRUE(svg) << svg.error().message;
  const auto doc = testing::ParseSvg(*svg);
  ASSERT_TRUE(doc.well_formed) << doc.error;
  EXPECT_EQ(doc.classes.at("node"), static_cast<int>((*tree)["nodes"].size()));
}

}  // namespace
}  // namespace ra::plots
