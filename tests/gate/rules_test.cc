// Gate rules are read strictly: bad rules are field errors naming the rule.
#include <gtest/gtest.h>

#include "gate/rules.h"

namespace ra::gate {
namespace {

Error RulesError(const char* text) {
  auto r = RulesFromJson(nlohmann::json::parse(text));
  EXPECT_FALSE(r.has_value()) << text;
  return r ? Error{} : r.error();
}

TEST(GateRules, AbsentRulesMeanNotWorseAtNinetyFivePercent) {
  auto r = RulesFromJson(nullptr);
  ASSERT_TRUE(r.has_value());
  EXPECT_EQ(r->not_worse_level, 0.95);
  EXPECT_FALSE(r->min_success_rate.has_value());
  EXPECT_EQ(ToJson(*r), nlohmann::json::parse(R"({"not_worse": {"level": 0.95}})"));
}

TEST(GateRules, EveryRuleRoundTripsCanonically) {
  auto r = RulesFromJson(nlohmann::json::parse(R"({
    "not_worse": true, "min_success_rate": 0.9, "max_mean_abs_d": 0.5, "min_mpc_fraction": 0.25,
    "forbid_warnings": ["negative-living", "leaving-pays", "leaving-pays"]})"));
  ASSERT_TRUE(r.has_value());
  const auto j = ToJson(*r);
  EXPECT_EQ(j["not_worse"]["level"], 0.95);
  EXPECT_EQ(j["forbid_warnings"], nlohmann::json::parse(R"(["leaving-pays", "negative-living"])"));
  auto again = RulesFromJson(j);
  ASSERT_TRUE(again.has_value());
  EXPECT_EQ(ToJson(*again), j);
}

TEST(GateRules, UnknownRuleIsAFieldError) {
  const Error e = RulesError(R"({"min_sucess_rate": 0.9})");
  EXPECT_EQ(e.kind, ErrorKind::kInvalidArgument);
  EXPECT_EQ(e.field, "rules.min_sucess_rate");
  EXPECT_NE(e.message.find("unknown rule"), std::string::npos);
}

TEST(GateRules, ThresholdsOutOfRangeAreFieldErrors) {
  EXPECT_EQ(RulesError(R"({"min_success_rate": 1.5})").field, "rules.min_success_rate");
  EXPECT_EQ(RulesError(R"({"max_mean_abs_d": -1})").field, "rules.max_mean_abs_d");
  EXPECT_EQ(RulesError(R"({"min_mpc_fraction": "high"})").field, "rules.min_mpc_fraction");
  EXPECT_EQ(RulesError(R"({"not_worse": {"level": 0.2}})").field, "rules.not_worse.level");
  EXPECT_EQ(RulesError(R"({"not_worse": {"alpha": 0.05}})").field, "rules.not_worse.alpha");
  const Error e = RulesError(R"({"forbid_warnings": ["leaving-pays", "pays-to-leave"]})");
  EXPECT_EQ(e.field, "rules.forbid_warnings[1]");
  EXPECT_NE(e.message.find("leaving-pays"), std::string::npos);  // lists the known codes
  EXPECT_EQ(RulesError(R"([1, 2])").field, "rules");
}

TEST(GateRules, TurningEveryRuleOffIsRefused) {
  EXPECT_EQ(RulesError(R"({"not_worse": false})").field, "rules");
}

}  // namespace
}  // namespace ra::gate
