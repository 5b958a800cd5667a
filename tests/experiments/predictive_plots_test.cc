// The predictive-validity study's scatter plots (predictive_plots.cc) from a fixed small
// score table: one plot per column under its documented file name, one labelled point per
// reward placed by its predicted rank (x) and its trained rank (y), the points that agree
// on the dashed y = x diagonal, and the axis labels, title and τ subtitle in the SVG.
#include <cmath>
#include <map>
#include <regex>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "experiments/predictive_validity/predictive_study.h"

namespace ra::experiments {
namespace {

const std::vector<std::string> kNames = {"alpha", "bravo", "charlie", "delta"};

// Predicted ranks 1, 2, 3, 4; trained ranks 1, 3, 2, 4 (higher = better, so negated).
ScoredLevel Column(const std::string& label, const std::string& target) {
  ScoredLevel c;
  c.label = label;
  c.target = target;
  c.trained = {-1, -3, -2, -4};
  c.predicted["combined"] = {-1, -2, -3, -4};
  RankAgreement g;
  g.tau = 2.0 / 3.0;
  g.tau_lo = 0.1;
  g.tau_hi = 1.0;
  c.agreement["combined"] = g;
  return c;
}

struct Point {
  double x = 0, y = 0;
};

// Each point's label, drawn 6 px right of and 4 px above its marker: the marker's centre.
std::map<std::string, Point> Points(const std::string& svg, int* count) {
  std::map<std::string, Point> out;
  const std::regex label(R"re(<text x="([-0-9.]+)" y="([-0-9.]+)" text-anchor="start" class="point-label">([^<]*)</text>)re");
  *count = 0;
  for (auto it = std::sregex_iterator(svg.begin(), svg.end(), label); it != std::sregex_iterator(); ++it) {
    ++*count;
    out[(*it)[3]] = {std::stod((*it)[1]) - 6, std::stod((*it)[2]) + 4};
  }
  return out;
}

TEST(PredictivePlots, OnePointPerRewardAtItsRanksWithTheAxisLabels) {
  PredictiveScores scores;
  scores.columns = {Column("10 m/s", "steering DQN"), Column("10 m/s", "paper agent (spec, 4 frames)"),
                    Column("areas", "steering DQN")};
  auto plots = PredictivePlots(scores, kNames);
  ASSERT_TRUE(plots) << plots.error().message;
  ASSERT_EQ(plots->size(), 3u);
  EXPECT_EQ((*plots)[0].name, "scatter_10.svg");
  EXPECT_EQ((*plots)[1].name, "scatter_10_paper_agent.svg");
  EXPECT_EQ((*plots)[2].name, "scatter_areas.svg");

  const std::string& svg = (*plots)[0].svg;
  EXPECT_NE(svg.find("predicted learner rank (combined rule, 1 = best)"), std::string::npos);
  EXPECT_NE(svg.find("trained agents&#39; rank (1 = best)"), std::string::npos);
  EXPECT_NE(svg.find("Predicted against trained, 10 m/s (steering DQN)"), std::string::npos);
  EXPECT_NE(svg.find("combined rule: tau +0.67 [+0.10, +1.00] over 4 rewards"), std::string::npos);
  EXPECT_NE((*plots)[1].svg.find("10 m/s (paper agent (spec, 4 frames))"), std::string::npos);

  int count = 0;
  const auto p = Points(svg, &count);
  ASSERT_EQ(count, 4) << "one point per reward";
  ASSERT_EQ(p.size(), 4u);
  const Point a = p.at("alpha"), b = p.at("bravo"), c = p.at("charlie"), d = p.at("delta");
  // x: predicted ranks 1 < 2 < 3 < 4, evenly spaced.
  EXPECT_LT(a.x, b.x);
  EXPECT_LT(b.x, c.x);
  EXPECT_LT(c.x, d.x);
  EXPECT_NEAR(b.x - a.x, c.x - b.x, 0.05);
  EXPECT_NEAR(c.x - b.x, d.x - c.x, 0.05);
  // y: trained ranks alpha 1, charlie 2, bravo 3, delta 4; rank 1 lowest on the page
  // (SVG y grows downwards), one rank step the same length as on x (the axes match).
  EXPECT_GT(a.y, c.y);
  EXPECT_GT(c.y, b.y);
  EXPECT_GT(b.y, d.y);
  EXPECT_NEAR(a.y - c.y, b.x - a.x, 0.05);
  EXPECT_NEAR(b.y - d.y, b.x - a.x, 0.05);

  // The dashed diagonal passes through the points that agree (alpha, delta), not the others.
  const std::regex diag(R"re(<line x1="([-0-9.]+)" y1="([-0-9.]+)" x2="([-0-9.]+)" y2="([-0-9.]+)" stroke="#888888" stroke-dasharray="4 4")re");
  std::smatch m;
  ASSERT_TRUE(std::regex_search(svg, m, diag)) << "no diagonal";
  const double x1 = std::stod(m[1]), y1 = std::stod(m[2]), x2 = std::stod(m[3]), y2 = std::stod(m[4]);
  const auto off_line = [&](const Point& q) {
    return std::abs((x2 - x1) * (y1 - q.y) - (x1 - q.x) * (y2 - y1)) / std::hypot(x2 - x1, y2 - y1);
  };
  EXPECT_LT(off_line(a), 0.05);
  EXPECT_LT(off_line(d), 0.05);
  EXPECT_GT(off_line(b), 10);
  EXPECT_GT(off_line(c), 10);
}

TEST(PredictivePlots, ANonFiniteScoreIsAnError) {
  PredictiveScores scores;
  scores.columns = {Column("10 m/s", "steering DQN")};
  scores.columns[0].trained[2] = NAN;
  EXPECT_FALSE(PredictivePlots(scores, kNames));
}

}  // namespace
}  // namespace ra::experiments
