// The ladder chart on hand-made reports: one series per candidate, its points, CI bands
// and skipped levels; the level axis; escaping; malformed input as errors.
#include "plots/ladder_svg.h"

#include <algorithm>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "plots/svg_files.h"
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

int Count(const testing::SvgDoc& doc, const std::string& cls) {
  auto it = doc.classes.find(cls);
  return it == doc.classes.end() ? 0 : it->second;
}

TEST(LadderSvg, OneSeriesPerCandidateWithPointsBandsAndSkippedLevels) {
  auto svg = LadderSvg(testing::LadderReportJson(3));
  ASSERT_TRUE(svg) << svg.error().message;
  const auto doc = ParseSvg(*svg);
  ASSERT_TRUE(doc.well_formed) << doc.error;
  EXPECT_EQ(doc.root, "svg");
  // Drawn worst first so the best line is on top.
  EXPECT_EQ(doc.series, (std::vector<std::string>{"paper_r3", kEvilName, "paper_r1"}));
  EXPECT_EQ(Count(doc, "point"), 8);    // 3 × 3 levels but one skipped
  EXPECT_EQ(Count(doc, "skipped"), 1);  // paper_r3 at 50 m/s
  EXPECT_EQ(Count(doc, "skipped-line"), 1);
  EXPECT_EQ(Count(doc, "ci-band"), 3);  // every candidate has a run of ≥ 2 measured levels
  EXPECT_EQ(Count(doc, "mean-line"), 3);
  EXPECT_EQ(Count(doc, "ceiling"), 1);  // max_steps from the report's config
  for (const char* level : {"10", "30", "50"}) EXPECT_TRUE(HasText(doc, level)) << level;
  EXPECT_TRUE(HasText(doc, "speed (m/s)"));
  EXPECT_TRUE(HasText(doc, "harder \xE2\x86\x92"));
  EXPECT_TRUE(HasText(doc, "skipped (clearly failed 30"));
  EXPECT_TRUE(HasText(doc, "area \xE2\x89\xA4" "0.50"));  // the stopped candidate's area is an upper bound
  EXPECT_TRUE(HasText(doc, "\xE2\x89\x88"));  // 1 vs 2 are not separated
  EXPECT_TRUE(HasText(doc, kEvilName));
  EXPECT_EQ(doc.elements.count("img"), 0u);
  EXPECT_EQ(doc.elements.count("script"), 0u);
}

TEST(LadderSvg, TheLadderObjectAloneAndOtherAxes) {
  nlohmann::json ladder = testing::LadderReportJson(2)["ladder"];
  ladder["axis"] = "iterations";
  ladder["levels"] = {5, 20, 200};
  auto svg = LadderSvg(ladder);
  ASSERT_TRUE(svg) << svg.error().message;
  const auto doc = ParseSvg(*svg);
  ASSERT_TRUE(doc.well_formed) << doc.error;
  EXPECT_EQ(doc.series.size(), 2u);
  EXPECT_EQ(Count(doc, "ceiling"), 0);  // no config: no max_steps
  EXPECT_TRUE(HasText(doc, "\xE2\x86\x90 harder"));  // fewer iterations are harder: to the left
  EXPECT_TRUE(HasText(doc, "200"));
  // A single candidate that skipped everything after the first level still draws.
  nlohmann::json lone = testing::LadderReportJson(2)["ladder"];
  lone["candidates"].erase(0);
  lone["candidates"][0]["levels"][1] = {{"level", 30}, {"skipped", true}};
  const auto doc2 = ParseSvg(*LadderSvg(lone));
  ASSERT_TRUE(doc2.well_formed) << doc2.error;
  EXPECT_EQ(Count(doc2, "skipped"), 2);
  EXPECT_EQ(Count(doc2, "ci-band"), 0);  // one measured level: a whisker, no band
  EXPECT_EQ(Count(doc2, "whisker"), 1);
}

TEST(LadderSvg, MalformedInputIsAnError) {
  const nlohmann::json good = testing::LadderReportJson(2)["ladder"];
  std::vector<nlohmann::json> bad = {nlohmann::json::array(), testing::RankReportJson(2), {{"ladder", 3}}};
  nlohmann::json j = good;
  j["levels"] = nlohmann::json::array();
  bad.push_back(j);
  j = good;
  j["levels"] = {10, "fast", 50};
  bad.push_back(j);
  j = good;
  j["candidates"] = {{"name", "x"}};
  bad.push_back(j);
  j = good;
  j["candidates"] = nlohmann::json::array({3});
  bad.push_back(j);
  j = good;
  j["candidates"][0]["levels"].erase(0);
  bad.push_back(j);
  j = good;
  j["candidates"][1]["levels"][0] = "row";
  bad.push_back(j);
  for (const auto& b : bad) {
    auto svg = LadderSvg(b);
    ASSERT_FALSE(svg) << b.dump().substr(0, 120);
    EXPECT_EQ(svg.error().kind, ErrorKind::kInvalidArgument);
    EXPECT_EQ(svg.error().code, "bad_plot_input");
  }
  EXPECT_NE(LadderSvg(j).error().message.find("is not an object"), std::string::npos);
  // No candidates at all is a valid (empty) ladder.
  j = good;
  j["candidates"] = nlohmann::json::array();
  const auto empty = ParseSvg(*LadderSvg(j));
  EXPECT_TRUE(empty.well_formed) << empty.error;
  EXPECT_TRUE(HasText(empty, "no candidates"));
}

TEST(LadderSvg, WriteRankSvgsAddsLadderSvgOnlyWithALadder) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "ra_plots_test_ladder";
  std::filesystem::remove_all(dir);
  ASSERT_TRUE(WriteRankSvgs(dir.string(), testing::RankReportJson(2)));
  EXPECT_FALSE(std::filesystem::exists(dir / "ladder.svg"));
  ASSERT_TRUE(WriteRankSvgs(dir.string(), testing::LadderReportJson(2)));
  std::ifstream in(dir / "ladder.svg");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(ParseSvg(text).series.size(), 2u);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace ra::plots
