#include "plots/svg_writer.h"

#include <gtest/gtest.h>

#include "plots/scale.h"
#include "tests/plots/fixtures.h"
#include "tests/plots/svg_check.h"

namespace ra::plots {
namespace {

TEST(EscapeXml, EscapesMarkupAndQuotes) {
  EXPECT_EQ(EscapeXml(testing::kEvilName), "&lt;img src=x onerror=alert(1)&gt;");
  EXPECT_EQ(EscapeXml("a&b\"c'd"), "a&amp;b&quot;c&#39;d");
  EXPECT_EQ(EscapeXml("line\nnext"), "line&#10;next");
}

TEST(EscapeXml, ReplacesInvalidUtf8AndDropsControls) {
  EXPECT_EQ(EscapeXml(std::string("a\xFF" "b")), "a\xEF\xBF\xBD" "b");
  EXPECT_EQ(EscapeXml(std::string("a\x01\x1F" "b")), "ab");
  EXPECT_EQ(EscapeXml(std::string("\xC0\xAF")), "\xEF\xBF\xBD\xEF\xBF\xBD");  // overlong '/'
  EXPECT_EQ(EscapeXml(std::string("\xED\xA0\x80")).find("\xED"), std::string::npos);  // surrogate
  EXPECT_EQ(EscapeXml("δ ≈ 0.1"), "δ ≈ 0.1");
  EXPECT_EQ(EscapeXml(std::string("x\0y", 3)), "xy");
}

TEST(Num, FixedTwoDecimalsWithoutTrailingZeros) {
  EXPECT_EQ(Num(12.5), "12.5");
  EXPECT_EQ(Num(-3), "-3");
  EXPECT_EQ(Num(0.004), "0");
  EXPECT_EQ(Num(-0.001), "0");
  EXPECT_EQ(Num(1.236), "1.24");
  EXPECT_EQ(Num(std::numeric_limits<double>::quiet_NaN()), "0");
}

TEST(Ellipsize, CutsOnCodePoints) {
  EXPECT_EQ(Ellipsize("short", 10), "short");
  EXPECT_EQ(Ellipsize("abcdefgh", 5), "abcd\xE2\x80\xA6");
  EXPECT_EQ(Ellipsize("δδδδδδ", 3), "δδ\xE2\x80\xA6");
}

TEST(SvgWriter, ProducesWellFormedDocumentWithEscapedUserText) {
  SvgWriter svg(100, 50, std::string("title ") + testing::kEvilName);
  svg.Open("g", {{"class", "series"}, {"data-series", testing::kEvilName}});
  svg.Label(1, 2, std::string("\"quoted\" & ") + testing::kEvilName);
  svg.Close();
  const auto doc = testing::ParseSvg(svg.Finish());
  ASSERT_TRUE(doc.well_formed) << doc.error;
  EXPECT_EQ(doc.root, "svg");
  EXPECT_EQ(doc.elements.count("img"), 0u);
  ASSERT_EQ(doc.series.size(), 1u);
  EXPECT_EQ(doc.series[0], testing::kEvilName);
  EXPECT_EQ(doc.texts.back(), std::string("\"quoted\" & ") + testing::kEvilName);
}

TEST(PathData, BreaksOnNonFinitePoints) {
  PathData p;
  p.Point(0, 0);
  p.Point(1, 1);
  p.Point(std::numeric_limits<double>::quiet_NaN(), 2);
  p.Point(3, 3);
  EXPECT_EQ(p.str(), "M0 0L1 1M3 3");
}

TEST(NiceTicks, CoverTheDomainWithRoundSteps) {
  const Ticks t = NiceTicks(3, 197, 6);
  EXPECT_LE(t.lo, 3);
  EXPECT_GE(t.hi, 197);
  EXPECT_DOUBLE_EQ(t.step, 50);
  EXPECT_EQ(t.values.front(), 0);
  EXPECT_EQ(t.values.back(), 200);
  const Ticks flat = NiceTicks(5, 5);
  EXPECT_LT(flat.lo, 5);
  EXPECT_GT(flat.hi, 5);
  const Ticks bad = NiceTicks(std::numeric_limits<double>::infinity(), 1);
  EXPECT_FALSE(bad.values.empty());
}

TEST(TickLabel, UsesTheStepsDecimals) {
  EXPECT_EQ(TickLabel(0.25, 0.25), "0.25");
  EXPECT_EQ(TickLabel(100, 50), "100");
  EXPECT_EQ(TickLabel(-0.0, 0.5), "0.0");
  EXPECT_EQ(TickLabel(2e6, 1e6), "2e+06");
}

}  // namespace
}  // namespace ra::plots
