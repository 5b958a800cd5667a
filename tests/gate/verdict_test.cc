// Rule evaluation on constructed figures: which rules fail, and what their reasons say.
#include <gtest/gtest.h>

#include "gate/verdict.h"

namespace ra::gate {
namespace {

sim::PolicyStats Stats(std::vector<double> steps, std::vector<double> abs_d, int max_steps = 100) {
  sim::PolicyStats s;
  s.steps = steps;
  s.abs_d = abs_d;
  s.episodes = static_cast<int>(steps.size());
  double sum = 0, d = 0;
  int ok = 0;
  for (std::size_t i = 0; i < steps.size(); ++i) {
    sum += steps[i];
    d += abs_d[i];
    ok += steps[i] >= max_steps ? 1 : 0;
  }
  s.mean_steps = sum / s.episodes;
  s.mean_abs_d = d / s.episodes;
  s.success_rate = static_cast<double>(ok) / s.episodes;
  return s;
}

Rules NotWorseOnly() {
  Rules r;
  r.not_worse_level = 0.95;
  return r;
}

bool Contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

TEST(GateVerdict, ClearlyFewerStepsFailsNotWorseWithFigureCiAndThreshold) {
  Measurements m;
  m.candidate = Stats({40, 50, 45, 60, 55, 42}, {0.3, 0.3, 0.3, 0.3, 0.3, 0.3});
  m.baseline = Stats({100, 100, 100, 100, 100, 100}, {0.2, 0.2, 0.2, 0.2, 0.2, 0.2});
  const Verdict v = Evaluate(NotWorseOnly(), m);
  EXPECT_FALSE(v.pass);
  ASSERT_EQ(v.reasons.size(), 1u);
  const std::string& reason = v.reasons[0];
  EXPECT_TRUE(Contains(reason, "not_worse")) << reason;
  EXPECT_TRUE(Contains(reason, "steps")) << reason;
  EXPECT_TRUE(Contains(reason, "95 % CI [")) << reason;
  ASSERT_TRUE(v.rules[0].ci.has_value());
  EXPECT_LT(v.rules[0].ci->hi, 0);
  EXPECT_LT(*v.rules[0].value, 0);
}

TEST(GateVerdict, BetterOnStepsPasses) {
  Measurements m;
  m.candidate = Stats({100, 100, 100, 100, 100, 100}, {0.5, 0.5, 0.5, 0.5, 0.5, 0.5});
  m.baseline = Stats({40, 50, 45, 60, 55, 42}, {0.1, 0.1, 0.1, 0.1, 0.1, 0.1});
  const Verdict v = Evaluate(NotWorseOnly(), m);
  EXPECT_TRUE(v.pass);  // steps decide; |d| is read only when steps tie
  EXPECT_TRUE(v.reasons.empty());
}

TEST(GateVerdict, IdenticalPairIsNotSeparatedAndPasses) {
  Measurements m;
  m.candidate = Stats({100, 80, 100, 60}, {0.2, 0.4, 0.3, 0.5});
  m.baseline = m.candidate;
  const Verdict v = Evaluate(NotWorseOnly(), m);
  EXPECT_TRUE(v.pass);
  EXPECT_TRUE(Contains(v.rules[0].message, "not separated")) << v.rules[0].message;
}

TEST(GateVerdict, WhereStepsTieAClearlyWorseAbsDFails) {
  Measurements m;
  m.candidate = Stats({100, 100, 100, 99, 100}, {0.61, 0.72, 0.65, 0.70, 0.66});
  m.baseline = Stats({100, 100, 100, 100, 100}, {0.11, 0.12, 0.10, 0.13, 0.12});
  const Verdict v = Evaluate(NotWorseOnly(), m);
  EXPECT_FALSE(v.pass);
  EXPECT_TRUE(Contains(v.reasons[0], "steps tie")) << v.reasons[0];
  EXPECT_TRUE(Contains(v.reasons[0], "|d|")) << v.reasons[0];
  EXPECT_GT(v.rules[0].ci->lo, 0);
}

TEST(GateVerdict, AHigherLevelNeedsMoreEvidence) {
  Measurements m;  // a difference just separated at 80 % but not at 99.9 %
  m.candidate = Stats({90, 100, 80, 100, 95, 100}, {0.2, 0.2, 0.2, 0.2, 0.2, 0.2});
  m.baseline = Stats({100, 100, 100, 100, 100, 100}, {0.2, 0.2, 0.2, 0.2, 0.2, 0.2});
  Rules loose, strict;
  loose.not_worse_level = 0.8;
  strict.not_worse_level = 0.999;
  EXPECT_FALSE(Evaluate(loose, m).pass);
  EXPECT_TRUE(Evaluate(strict, m).pass);
}

TEST(GateVerdict, ThresholdRulesNameValueCiAndThreshold) {
  Measurements m;
  m.candidate = Stats({100, 100, 30, 100}, {0.4, 0.6, 0.5, 0.5});
  m.baseline = m.candidate;
  m.candidate_warnings = {"unused-param", "negative-living"};
  Rules r;
  r.min_success_rate = 0.9;
  r.max_mean_abs_d = 0.3;
  r.forbid_warnings = std::vector<std::string>{"leaving-pays", "negative-living"};
  const Verdict v = Evaluate(r, m);
  EXPECT_FALSE(v.pass);
  ASSERT_EQ(v.rules.size(), 3u);
  ASSERT_EQ(v.reasons.size(), 3u);
  EXPECT_TRUE(Contains(v.reasons[0], "0.750")) << v.reasons[0];  // 3 of 4
  EXPECT_TRUE(Contains(v.reasons[0], ">= 0.9")) << v.reasons[0];
  EXPECT_TRUE(Contains(v.reasons[0], "Wilson 95 % CI [")) << v.reasons[0];
  EXPECT_TRUE(Contains(v.reasons[1], "0.5000")) << v.reasons[1];
  EXPECT_TRUE(Contains(v.reasons[1], "<= 0.3 m")) << v.reasons[1];
  EXPECT_TRUE(Contains(v.reasons[2], "[negative-living]")) << v.reasons[2];
  EXPECT_FALSE(Contains(v.reasons[2], "found [leaving-pays")) << v.reasons[2];

  r.min_success_rate = 0.75;
  r.max_mean_abs_d = 0.5;
  r.forbid_warnings = std::vector<std::string>{"leaving-pays"};
  EXPECT_TRUE(Evaluate(r, m).pass);
}

TEST(GateVerdict, MpcFractionWithoutTheBoundCannotPass) {
  Measurements m;
  m.candidate = Stats({100, 100}, {0.1, 0.1});
  m.baseline = m.candidate;
  Rules r;
  r.min_mpc_fraction = 0.5;
  EXPECT_FALSE(Evaluate(r, m).pass);
  m.mpc_attached = true;
  m.mpc_fractions = {0.8, 0.9};
  const Verdict v = Evaluate(r, m);
  EXPECT_TRUE(v.pass);
  EXPECT_NEAR(*v.rules[0].value, 0.85, 1e-12);
  m.mpc_fractions = {0.2, 0.3};
  EXPECT_FALSE(Evaluate(r, m).pass);
}

TEST(GateVerdict, JsonHasVerdictReasonsAndOneEntryPerRule) {
  Measurements m;
  m.candidate = Stats({100, 100, 100}, {0.1, 0.2, 0.1});
  m.baseline = m.candidate;
  Rules r = NotWorseOnly();
  r.min_success_rate = 1.0;
  const auto j = ToJson(Evaluate(r, m));
  EXPECT_EQ(j["verdict"], "pass");
  EXPECT_TRUE(j["reasons"].empty());
  ASSERT_EQ(j["rules"].size(), 2u);
  EXPECT_EQ(j["rules"][0]["rule"], "not_worse");
  EXPECT_EQ(j["rules"][1]["rule"], "min_success_rate");
  EXPECT_EQ(j["rules"][1]["value"], 1.0);
  EXPECT_TRUE(j["rules"][1]["ci"].is_array());
}

}  // namespace
}  // namespace ra::gate
