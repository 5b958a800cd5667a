// The level chart on hand-made panels: one series per line with its points, CI bands and
// whiskers only where an interval is given, hollow markers, a break at a missing level,
// the shared ceiling, escaping, and malformed input as errors.
#include "plots/level_chart.h"

#include <algorithm>

#include <gtest/gtest.h>

#include "tests/plots/fixtures.h"
#include "tests/plots/svg_check.h"

namespace ra::plots {
namespace {

using testing::kEvilName;
using testing::ParseSvg;

int Count(const testing::SvgDoc& doc, const std::string& cls) {
  auto it = doc.classes.find(cls);
  return it == doc.classes.end() ? 0 : it->second;
}

bool HasText(const testing::SvgDoc& doc, const std::string& needle) {
  return std::any_of(doc.texts.begin(), doc.texts.end(),
                     [&](const std::string& t) { return t.find(needle) != std::string::npos; });
}

LevelChart TwoPanels() {
  LevelChart c;
  c.title = "Steps per level";
  c.ceiling = 1000;
  LevelPanel mcts{"MCTS", "speed (m/s)", {"10", "30", "50"}, {}};
  mcts.lines.push_back({"a (MCTS)", StyleFor(0), false, {1000, 900, 400}, {1000, 850, 300}, {1000, 950, 500}});
  mcts.lines.push_back({kEvilName, StyleFor(1), false, {1000, 700, 200}, {}, {}});
  LevelPanel dqn{"DQN", "training steps", {"25k", "50k"}, {}};
  dqn.lines.push_back({"a (DQN)", StyleFor(0), true, {300, kAbsent}, {}, {}});
  c.panels = {mcts, dqn};
  c.legend = {{"a", StyleFor(0), Sample::kMarker}, {"DQN: hollow", CeilingStyle(), Sample::kLineAndMarker, true}};
  return c;
}

TEST(LevelChart, OneSeriesPerLineWithBandsOnlyWhereGiven) {
  auto svg = LevelChartSvg(TwoPanels());
  ASSERT_TRUE(svg) << svg.error().message;
  const auto doc = ParseSvg(*svg);
  ASSERT_TRUE(doc.well_formed) << doc.error;
  EXPECT_EQ(doc.series.size(), 3u);
  EXPECT_EQ(Count(doc, "panel"), 2);
  EXPECT_EQ(Count(doc, "ci-band"), 1);     // only the first MCTS line has intervals
  EXPECT_EQ(Count(doc, "whisker"), 1);
  EXPECT_EQ(Count(doc, "point"), 3 + 3 + 1);  // the DQN line's missing level has no point
  EXPECT_EQ(Count(doc, "ceiling"), 2);
  EXPECT_TRUE(HasText(doc, "training steps"));
  EXPECT_TRUE(HasText(doc, "a (MCTS) at 30: mean 900.0, 95 % CI [850.0, 950.0]"));
  EXPECT_TRUE(std::find(doc.series.begin(), doc.series.end(), kEvilName) != doc.series.end());
  EXPECT_NE(svg->find("fill=\"#ffffff\""), std::string::npos);  // hollow markers
}

TEST(LevelChart, MalformedInputIsAnError) {
  EXPECT_FALSE(LevelChartSvg(LevelChart{}));
  LevelChart c = TwoPanels();
  c.panels[0].lines[0].mean.pop_back();
  auto bad = LevelChartSvg(c);
  ASSERT_FALSE(bad);
  EXPECT_EQ(bad.error().code, "bad_plot_input");
  c = TwoPanels();
  c.panels[1].levels.clear();
  c.panels[1].lines.clear();
  EXPECT_FALSE(LevelChartSvg(c));
}

}  // namespace
}  // namespace ra::plots
