// The gate end to end on the real ranking (tiny budgets): a centering reward against a
// constant-survival baseline, both ways round, and a reward against itself.
#include <gtest/gtest.h>

#include "gate/gate.h"

namespace ra::gate {
namespace {

// Centering pays for staying near the centerline; survival pays the same for any in-lane
// state, so its planner wanders inside the lane.
constexpr const char* kCentering = "off_track ? -10 : 1 - abs(d)";
constexpr const char* kSurvival = "off_track ? 0 : 1";

GateSide Side(const std::string& name, const char* source) {
  auto r = reward::Compile(source);
  EXPECT_TRUE(r.has_value()) << source;
  return {name, std::make_shared<const reward::CompiledReward>(std::move(*r))};
}

GateConfig Tiny() {
  auto c = GateConfigFromJson(nlohmann::json::parse(R"({
    "tracks": {"seed": 0, "count": 6},
    "mcts": {"iterations": 30, "depth": 15},
    "env": {"max_steps": 120}})"));
  EXPECT_TRUE(c.has_value()) << (c ? "" : c.error().message);
  return *c;
}

TEST(Gate, CenteringAgainstSurvivalPassesAndTheReverseFailsNotWorse) {
  const GateConfig config = Tiny();
  auto forward = RunGate(Side("centering", kCentering), Side("survival", kSurvival), config);
  ASSERT_TRUE(forward.has_value()) << forward.error().message;
  EXPECT_TRUE(forward->verdict.pass) << ToJson(*forward).dump(2);

  auto reverse = RunGate(Side("survival", kSurvival), Side("centering", kCentering), config);
  ASSERT_TRUE(reverse.has_value()) << reverse.error().message;
  EXPECT_FALSE(reverse->verdict.pass) << ToJson(*reverse).dump(2);
  ASSERT_EQ(reverse->verdict.reasons.size(), 1u);
  EXPECT_EQ(reverse->verdict.reasons[0].rfind("not_worse:", 0), 0u) << reverse->verdict.reasons[0];
  EXPECT_EQ(reverse->measured.candidate.name, "survival");
}

TEST(Gate, IdenticalCandidateAndBaselinePass) {
  auto r = RunGate(Side("same", kCentering), Side("same", kCentering), Tiny());
  ASSERT_TRUE(r.has_value()) << r.error().message;
  EXPECT_TRUE(r->verdict.pass);
  EXPECT_EQ(r->measured.candidate.steps, r->measured.baseline.steps);
  EXPECT_NE(r->verdict.rules[0].message.find("not separated"), std::string::npos) << r->verdict.rules[0].message;
}

TEST(Gate, ForbiddenAuditWarningFailsWithItsCode) {
  GateConfig config = Tiny();
  config.rules.forbid_warnings = std::vector<std::string>{"negative-living"};
  auto r = RunGate(Side("negative", "off_track ? -10 : -abs(d) - 0.1"), Side("base", kCentering), config);
  ASSERT_TRUE(r.has_value()) << r.error().message;
  EXPECT_FALSE(r->verdict.pass);
  bool named = false;
  for (const auto& reason : r->verdict.reasons) named |= reason.find("[negative-living]") != std::string::npos;
  EXPECT_TRUE(named) << ToJson(*r).dump(2);
}

TEST(Gate, MpcFractionRuleAttachesTheBoundAndComparesWithTheThreshold) {
  GateConfig config = Tiny();
  config.rank.tracks = 3;
  config.rank.env.max_steps = 60;
  config.rules.min_mpc_fraction = 0.05;
  auto r = RunGate(Side("centering", kCentering), Side("survival", kSurvival), config);
  ASSERT_TRUE(r.has_value()) << r.error().message;
  ASSERT_TRUE(r->measured.mpc_attached);
  ASSERT_FALSE(r->measured.mpc_fractions.empty());
  const RuleOutcome& mpc = r->verdict.rules.back();
  ASSERT_EQ(mpc.rule, "min_mpc_fraction");
  ASSERT_TRUE(mpc.value.has_value() && mpc.ci.has_value());
  EXPECT_GT(*mpc.value, 0.05);  // a centering planner collects a real share of the optimum
  EXPECT_TRUE(mpc.passed);
  // The same figures against a threshold above them fail, naming value and threshold.
  Measurements m = r->measured;
  Rules strict;
  strict.min_mpc_fraction = std::min(1.0, *mpc.value + 0.01);
  if (*mpc.value + 0.01 <= 1.0) {
    const Verdict v = Evaluate(strict, m);
    EXPECT_FALSE(v.pass);
    EXPECT_NE(v.reasons[0].find("min_mpc_fraction"), std::string::npos);
  }
}

TEST(Gate, ANonFiniteRewardIsAnErrorNamingItsSide) {
  auto r = RunGate(Side("blowup", "off_track ? 0 : 1 / (d - d)"), Side("base", kCentering), Tiny());
  ASSERT_FALSE(r.has_value());
  EXPECT_EQ(r.error().code, "non_finite_reward");
  EXPECT_NE(r.error().message.find("candidate blowup"), std::string::npos) << r.error().message;
}

TEST(Gate, ConfigIsStrictAndNeedsTwoTracks) {
  auto bad = GateConfigFromJson(nlohmann::json::parse(R"({"adaptive": true})"));
  ASSERT_FALSE(bad.has_value());
  EXPECT_EQ(bad.error().field, "adaptive");
  auto one = GateConfigFromJson(nlohmann::json::parse(R"({"tracks": {"count": 1}})"));
  ASSERT_FALSE(one.has_value());
  EXPECT_EQ(one.error().field, "tracks.count");
  auto rules = GateConfigFromJson(nlohmann::json::parse(R"({"rules": {"nope": 1}})"));
  ASSERT_FALSE(rules.has_value());
  EXPECT_EQ(rules.error().field, "rules.nope");
  auto def = GateConfigFromJson(nlohmann::json::object());
  ASSERT_TRUE(def.has_value());
  EXPECT_EQ(def->rank.tracks, kDefaultGateTracks);
}

}  // namespace
}  // namespace ra::gate
