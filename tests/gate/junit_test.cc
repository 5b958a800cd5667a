// The JUnit report: well-formed XML (checked by xmllint when installed, as CI has it),
// one testcase per rule, a <failure> with the reason for each failed rule.
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "gate/junit.h"

namespace ra::gate {
namespace {

int Count(const std::string& s, const std::string& part) {
  int n = 0;
  for (std::size_t p = s.find(part); p != std::string::npos; p = s.find(part, p + 1)) ++n;
  return n;
}

Verdict TwoRulesOneFailed() {
  Verdict v;
  v.pass = false;
  v.rules.push_back({.rule = "not_worse", .passed = true, .message = "not_worse: not separated"});
  v.rules.push_back({.rule = "min_success_rate",
                     .passed = false,
                     .message = "min_success_rate: 0.5 < 0.9 & \"quoted\" <tag> 'x'"});
  v.reasons.push_back(v.rules[1].message);
  return v;
}

TEST(GateJUnit, OneTestcasePerRuleAndAFailurePerFailedRule) {
  const std::string xml = JUnitXml(TwoRulesOneFailed(), {"cand<1>", "base&2", 1.5});
  EXPECT_EQ(Count(xml, "<testcase "), 2);
  EXPECT_EQ(Count(xml, "<failure "), 1);
  EXPECT_NE(xml.find("tests=\"2\" failures=\"1\""), std::string::npos) << xml;
  EXPECT_NE(xml.find("name=\"min_success_rate\""), std::string::npos);
  EXPECT_NE(xml.find("&lt;tag&gt; &apos;x&apos;"), std::string::npos) << xml;
  EXPECT_NE(xml.find("cand&lt;1&gt; vs base&amp;2"), std::string::npos) << xml;
  EXPECT_EQ(xml.find("<tag>"), std::string::npos);
}

TEST(GateJUnit, ControlCharactersNeverReachTheXml) {
  EXPECT_EQ(XmlEscape(std::string("a\x01" "b\tc")), "a b\tc");
}

#ifdef RA_XMLLINT
TEST(GateJUnit, XmllintAcceptsTheReport) {
  const auto path = std::filesystem::temp_directory_path() / ("ra_junit_" + std::to_string(getpid()) + ".xml");
  {
    std::ofstream f(path);
    f << JUnitXml(TwoRulesOneFailed(), {"cand<1>", "base&2", 1.5});
  }
  const std::string cmd = std::string(RA_XMLLINT) + " --noout " + path.string() + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  ASSERT_NE(p, nullptr);
  char buf[512];
  std::string out;
  while (fgets(buf, sizeof buf, p) != nullptr) out += buf;
  EXPECT_EQ(pclose(p), 0) << out;
  EXPECT_TRUE(out.empty()) << out;
  std::filesystem::remove(path);
}
#endif

}  // namespace
}  // namespace ra::gate
