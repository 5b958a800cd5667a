// Every renderer: well-formed XML, the expected series, user strings as text only.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "plots/curve_svg.h"
#include "plots/mpc_svg.h"
#include "plots/ranking_svg.h"
#include "plots/svg_files.h"
#include "plots/trajectories_svg.h"
#include "plots/tree_layout.h"
#include "plots/tree_svg.h"
#include "sim/env_config.h"
#include "sim/track.h"
#include "tests/plots/fixtures.h"
#include "tests/plots/svg_check.h"

namespace ra::plots {
namespace {

using testing::kEvilName;
using testing::ParseSvg;

bool HasText(const testing::SvgDoc& doc, const std::string& needle) {
  return std::any_of(doc.texts.begin(), doc.texts.end(),
                     [&](const std::string& t) { return t.find(needle) != std::string::npos; });
}

void ExpectSafe(const testing::SvgDoc& doc) {
  ASSERT_TRUE(doc.well_formed) << doc.error;
  EXPECT_EQ(doc.root, "svg");
  EXPECT_EQ(doc.elements.count("img"), 0u);
  EXPECT_EQ(doc.elements.count("script"), 0u);
  EXPECT_GE(doc.elements.at("title"), 1);  // accessible name
}

TEST(RankingSvg, BarsReferencesAndEscapedNames) {
  auto svg = RankingSvg(testing::RankReportJson(4));
  ASSERT_TRUE(svg) << svg.error().message;
  const auto doc = ParseSvg(*svg);
  ExpectSafe(doc);
  EXPECT_EQ(doc.series, (std::vector<std::string>{"mean steps", "hold", "pure-pursuit"}));
  EXPECT_EQ(doc.classes.at("bar"), 4);
  EXPECT_EQ(doc.classes.at("whisker"), 4);
  EXPECT_TRUE(HasText(doc, kEvilName));
  EXPECT_TRUE(HasText(doc, "18446744073709551"));  // 64-bit seed printed exactly
  EXPECT_EQ(doc.classes.at("not-separated"), 1);   // row 2 vs 3 (row 4 is last: nothing to compare)
}

TEST(RankingSvg, MpcMarkersWhenRowsCarryThem) {
  auto svg = RankingSvg(testing::RankReportJson(3, true));
  ASSERT_TRUE(svg);
  const auto doc = ParseSvg(*svg);
  ExpectSafe(doc);
  EXPECT_EQ(doc.series, (std::vector<std::string>{"mean steps", "hold", "pure-pursuit", "mpc"}));
  nlohmann::json top = testing::RankReportJson(2);
  top["mpc"] = {{"mean_steps", 199.0}};
  const auto doc2 = ParseSvg(*RankingSvg(top));
  EXPECT_EQ(doc2.series, (std::vector<std::string>{"mean steps", "hold", "pure-pursuit", "MPC reference"}));
}

TEST(RankingSvg, ManyLongNamesAndEmptyReports) {
  nlohmann::json report = testing::RankReportJson(32);
  report["ranking"][5]["name"] = std::string(300, 'x');
  report["ranking"][6]["ci95"] = {nullptr, nullptr};  // a single episode has no interval
  const auto doc = ParseSvg(*RankingSvg(report));
  ExpectSafe(doc);
  EXPECT_EQ(doc.classes.at("bar"), 32);
  EXPECT_EQ(doc.classes.at("whisker"), 31);
  const auto empty = ParseSvg(*RankingSvg({{"ranking", nlohmann::json::array()}}));
  ExpectSafe(empty);
  EXPECT_EQ(empty.series.size(), 1u);
  EXPECT_FALSE(RankingSvg(nlohmann::json::object()));
  EXPECT_FALSE(RankingSvg(nlohmann::json::array()));
  EXPECT_EQ(RankingSvg({{"ranking", 3}}).error().code, "bad_plot_input");
}

// Paths along the centerline, one drifting out of the lane at the end.
TrajectoryPlot SamplePlot(const sim::Track& track, double w) {
  TrajectoryPlot plot;
  plot.seed = 7;
  plot.lane_half_width = w;
  for (int c = 0; c < 3; ++c) {
    CandidatePath p{c == 2 ? std::string(kEvilName) : "cand" + std::to_string(c), {}};
    for (int i = 0; i <= 60; ++i) {
      const sim::TrackPoint tp = track.At(i * 1.0);
      const double d = c == 1 ? 0.05 * i : 0.3 * c;  // candidate 1 leaves the lane after 30 m
      p.points.push_back({tp.x - d * std::sin(tp.theta), tp.y + d * std::cos(tp.theta)});
      if (c == 1 && d > w) break;
    }
    plot.paths.push_back(std::move(p));
  }
  return plot;
}

TEST(TrajectoriesSvg, EveryPathTheLaneAndOffTrackMarks) {
  const sim::EnvConfig env;
  const sim::Track track = sim::Track::Generate(7, env);
  TrajectoryPlot plot = SamplePlot(track, env.lane_half_width);
  auto doc = ParseSvg(TrajectoriesSvg(track, plot));
  ExpectSafe(doc);
  EXPECT_EQ(doc.series, (std::vector<std::string>{"cand0", "cand1", kEvilName}));
  EXPECT_EQ(doc.classes.at("lane-edge"), 2);
  EXPECT_EQ(doc.classes.at("off-track"), 1);  // only cand1's last point is outside
  plot.mpc = CandidatePath{"mpc", plot.paths[0].points};
  doc = ParseSvg(TrajectoriesSvg(track, plot));
  ExpectSafe(doc);
  EXPECT_EQ(doc.series.size(), 4u);
  EXPECT_EQ(doc.classes.at("mpc"), 1);
  const auto empty = ParseSvg(TrajectoriesSvg(track, TrajectoryPlot{}));
  ExpectSafe(empty);
  EXPECT_TRUE(empty.series.empty());
}

TEST(TrajectoriesSvg, PathsFromTheServiceArtifact) {
  const nlohmann::json doc = {{"seed", 0},
                              {"paths", {{{"name", "a"}, {"x", {0, 1, 2}}, {"y", {0, 0, 0}}},
                                         {{"name", "b"}, {"x", {0, 1}}, {"y", {0, 0.1}}}}}};
  auto paths = PathsFromJson(doc);
  ASSERT_TRUE(paths);
  ASSERT_EQ(paths->size(), 2u);
  EXPECT_EQ((*paths)[0].points.size(), 3u);
  EXPECT_FALSE(PathsFromJson({{"paths", {{{"x", {1}}, {"y", {}}}}}}));
  EXPECT_FALSE(PathsFromJson(nlohmann::json::object()));
}

TreeNode Node(int id, int parent, int action, int visits) {
  TreeNode n;
  n.id = id;
  n.parent = parent;
  n.action = action;
  n.visits = visits;
  return n;
}

TEST(TreeLayout, LayersAndOrdersChildren) {
  std::vector<TreeNode> nodes = {Node(0, -1, -1, 10), Node(1, 0, 2, 3), Node(2, 0, 0, 6), Node(3, 2, 1, 2),
                                 Node(4, 99, 0, 1)};
  const TreeLayout t = LayoutTree(nodes, 100);
  ASSERT_EQ(t.root, 0);
  EXPECT_EQ(t.max_depth, 2);
  EXPECT_EQ(t.leaves, 2);
  EXPECT_EQ(t.nodes[0].children, (std::vector<int>{2, 1}));  // action 0 before action 2
  EXPECT_EQ(t.nodes[3].depth, 2);
  EXPECT_EQ(t.nodes[4].depth, -1);  // orphan: not drawn
  EXPECT_DOUBLE_EQ(t.nodes[0].column, 0.5);
  // Pruning keeps the most visited nodes and the root.
  const TreeLayout pruned = LayoutTree(nodes, 2);
  EXPECT_EQ(pruned.nodes.size(), 2u);
  EXPECT_EQ(pruned.dropped, 3);
}

TEST(TreeSvg, OneCirclePerNodeAndPruning) {
  const nlohmann::json tree = testing::TreeJson(3);  // 1 + 3 + 9 + 27 nodes
  auto svg = TreeSvg(tree, std::string(kEvilName) + " · seed 0");
  ASSERT_TRUE(svg) << svg.error().message;
  const auto doc = ParseSvg(*svg);
  ExpectSafe(doc);
  EXPECT_EQ(doc.series, (std::vector<std::string>{"nodes"}));
  EXPECT_EQ(doc.classes.at("node"), 40);
  EXPECT_TRUE(HasText(doc, kEvilName));
  const nlohmann::json big = testing::TreeJson(7);  // 3280 nodes
  const auto big_doc = ParseSvg(*TreeSvg(big));
  ExpectSafe(big_doc);
  EXPECT_LE(big_doc.classes.at("node"), kMaxTreeNodesDrawn);
  EXPECT_TRUE(HasText(big_doc, "shown (visits"));
  EXPECT_FALSE(TreeSvg(nlohmann::json::object()));
  EXPECT_FALSE(TreeSvg({{"nodes", {{{"id", 0}, {"parent", 0}}}}}));  // no root
}

TEST(TreeSvg, SelectTreeUnwrapsTheKnownDocuments) {
  const nlohmann::json tree = testing::TreeJson(1);
  std::string name;
  EXPECT_EQ(*SelectTree({{"candidate", "w"}, {"seed", 0}, {"tree", tree}}, "", &name), tree);
  EXPECT_EQ(name, "w");
  const nlohmann::json cli = {{"seed", 0}, {"step", 20},
                              {"candidates", {{{"name", "a"}, {"tree", nullptr}}, {{"name", "b"}, {"tree", tree}}}}};
  EXPECT_EQ(*SelectTree(cli, "", &name), tree);
  EXPECT_EQ(name, "b");
  EXPECT_EQ(SelectTree(cli, "a", &name).error().code, "no_tree");
  EXPECT_EQ(*SelectTree(tree, "", nullptr), tree);
}

TEST(CurveSvg, RawAndSmoothedSeriesInTwoPanels) {
  nlohmann::json episodes = nlohmann::json::array();
  for (int i = 1; i <= 200; ++i) {
    episodes.push_back({{"step", i * 100}, {"seed", i}, {"steps", std::min(1000, i * 5)}, {"off_track", true},
                        {"return", 0.5 * i}, {"epsilon", 0.1}});
  }
  auto curve = CurveFromJson({{"episodes", episodes}, {"updates", nlohmann::json::array()}});
  ASSERT_TRUE(curve);
  curve->title = kEvilName;
  const auto doc = ParseSvg(CurveSvg(*curve));
  ExpectSafe(doc);
  EXPECT_EQ(doc.series, (std::vector<std::string>{"steps per episode", "steps (moving average)",
                                                  "return per episode", "return (moving average)"}));
  EXPECT_EQ(doc.elements.at("circle"), 2 * 200 + 2);  // one per episode per panel + 2 legend markers
  EXPECT_TRUE(HasText(doc, kEvilName));
  EXPECT_TRUE(CurveFromJson({{"curve", {{"episodes", episodes}}}}));
  EXPECT_FALSE(CurveFromJson({{"updates", 1}}));
  ExpectSafe(ParseSvg(CurveSvg(LearningCurveData{})));
}

TEST(CurveSvg, MovingAverage) {
  EXPECT_EQ(MovingAverage({1, 2, 3, 4}, 2), (std::vector<double>{1, 1.5, 2.5, 3.5}));
  EXPECT_EQ(MovingAverage({4}, 10), (std::vector<double>{4}));
  EXPECT_EQ(SmoothingWindow(10), 1);
  EXPECT_EQ(SmoothingWindow(100000), 100);
}

TEST(MpcSvg, PathAndSignals) {
  const sim::EnvConfig env;
  const sim::Track track = sim::Track::Generate(3, env);
  nlohmann::json rows = nlohmann::json::array();
  for (int t = 1; t <= 100; ++t) {
    const sim::TrackPoint p = track.At(t * 1.0);
    rows.push_back({{"t", t}, {"x", p.x}, {"y", p.y}, {"s", t * 1.0}, {"d", 0.1 * std::sin(t / 10.0)},
                    {"psi", 0.0}, {"delta", 0.05}, {"ddelta", 0.0}});
  }
  auto data = MpcFromJson({{"status", "optimal"}, {"steps_in_lane", 100}, {"trajectory", rows}});
  ASSERT_TRUE(data);
  data->seed = 3;
  const auto doc = ParseSvg(MpcSvg(track, *data));
  ExpectSafe(doc);
  EXPECT_EQ(doc.series, (std::vector<std::string>{"mpc path", "d", "delta"}));
  EXPECT_TRUE(HasText(doc, "optimal"));
  EXPECT_TRUE(MpcFromJson({{"mpc", {{"trajectory", rows}}}}));
  EXPECT_FALSE(MpcFromJson({{"status", "failed"}}));
  ExpectSafe(ParseSvg(MpcSvg(track, MpcPlotData{})));
}

TEST(WriteRankSvgs, WritesTheFilesTheCliPromises) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "ra_plots_test_svgs";
  std::filesystem::remove_all(dir);
  const sim::EnvConfig env;
  const sim::Track track = sim::Track::Generate(7, env);
  const nlohmann::json tree = testing::TreeJson(2);
  RankPictures pics{&track, SamplePlot(track, env.lane_half_width), &tree, "cand0 · seed 7"};
  ASSERT_TRUE(WriteRankSvgs(dir.string(), testing::RankReportJson(3), pics));
  for (const char* f : {"ranking.svg", "trajectories.svg", "tree.svg"}) {
    std::ifstream in(dir / f);
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    EXPECT_TRUE(ParseSvg(text).well_formed) << f;
  }
  std::filesystem::remove_all(dir);
  EXPECT_FALSE(WriteRankSvgs("/proc/no/such/dir", testing::RankReportJson(1)));
}

}  // namespace
}  // namespace ra::plots
