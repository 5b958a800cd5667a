// The static audit: ranges, dependencies and warnings with stable codes.
#include <algorithm>
#include <string>

#include <gtest/gtest.h>

#include "reward/audit.h"
#include "tests/reward/test_util.h"

namespace ra::reward {
namespace {

using testing::MustCompile;
using testing::ReadSpecFile;

AuditReport RunAudit(std::string_view src, const AuditBox& box = {}) {
  auto report = Audit(MustCompile(src), box);
  EXPECT_TRUE(report.has_value());
  return report.value_or(AuditReport{});
}

bool Has(const AuditReport& r, std::string_view code) {
  return std::any_of(r.warnings.begin(), r.warnings.end(),
                     [&](const AuditWarning& w) { return w.code == code; });
}

const AuditWarning* Find(const AuditReport& r, std::string_view code) {
  for (const auto& w : r.warnings) {
    if (w.code == code) return &w;
  }
  return nullptr;
}

TEST(Audit, LeavingPaysIsFlagged) {
  const auto r = RunAudit("off_track ? 50 : -abs(psi)");
  ASSERT_TRUE(Has(r, "leaving-pays"));
  const AuditWarning* w = Find(r, "leaving-pays");
  EXPECT_EQ(w->span.line, 1);
  EXPECT_EQ(w->span.col, 1);
  EXPECT_NE(w->message.find("always"), std::string::npos) << w->message;
  EXPECT_NEAR(r.off_track.lo, 50, 0);
  EXPECT_NEAR(r.in_lane.hi, 0, 0);
  // Leaving "can" pay when the penalty is smaller than the worst in-lane step.
  const auto weak = RunAudit("off_track ? -20 : vx * cos(psi) - vx * abs(d)");
  ASSERT_TRUE(Has(weak, "leaving-pays"));
  EXPECT_NE(Find(weak, "leaving-pays")->message.find("can pay"), std::string::npos);
}

TEST(Audit, NegativeLivingIsFlagged) {
  const auto r = RunAudit("off_track ? 0 : -1");
  EXPECT_TRUE(Has(r, "negative-living"));
  EXPECT_TRUE(Has(r, "leaving-pays"));  // 0 once beats -1 per step
  EXPECT_TRUE(Has(r, "constant-in-lane"));
  const auto never_positive = RunAudit("off_track ? -100 : -abs(d)");
  EXPECT_TRUE(Has(never_positive, "negative-living"));
  EXPECT_FALSE(Has(never_positive, "leaving-pays"));
}

TEST(Audit, PaperRewardThreeIsClean) {
  const auto r = RunAudit(ReadSpecFile("paper_r3.rwd"));
  EXPECT_FALSE(Has(r, "leaving-pays"));
  EXPECT_FALSE(Has(r, "negative-living"));
  EXPECT_FALSE(Has(r, "constant-in-lane"));
  EXPECT_TRUE(r.warnings.empty()) << r.warnings.front().code << ": " << r.warnings.front().message;
  EXPECT_NEAR(r.in_lane.lo, -1.15, 1e-9);
  EXPECT_NEAR(r.in_lane.hi, 1.0, 1e-9);
  EXPECT_EQ(r.off_track.lo, -10);
  EXPECT_EQ(r.off_track.hi, -10);
  EXPECT_EQ(r.range.lo, -10);
  EXPECT_EQ(r.depends_on,
            VarBit(Var::kD) | VarBit(Var::kPsi) | VarBit(Var::kVx) | VarBit(Var::kOffTrack));
  EXPECT_EQ(r.in_lane_depends_on, VarBit(Var::kD) | VarBit(Var::kPsi) | VarBit(Var::kVx));
}

TEST(Audit, PaperRewardsGetTheExpectedWarnings) {
  const auto r1 = RunAudit(ReadSpecFile("paper_r1.rwd"));
  EXPECT_TRUE(r1.warnings.empty()) << r1.warnings.front().code << ": " << r1.warnings.front().message;
  EXPECT_EQ(r1.off_track.hi, 0);  // |d| > w = 1.5 makes cos(psi) - |d| negative: clipped
  const auto r2 = RunAudit(ReadSpecFile("paper_r2.rwd"));
  EXPECT_TRUE(r2.warnings.empty()) << r2.warnings.front().code << ": " << r2.warnings.front().message;
  for (const char* name : {"paper_r4.rwd", "paper_r5.rwd"}) {
    const auto r = RunAudit(ReadSpecFile(name));
    ASSERT_EQ(r.warnings.size(), 1u) << name;
    EXPECT_EQ(r.warnings[0].code, "constant-in-lane") << name;
  }
}

TEST(Audit, UnusedParamAndLet) {
  const auto r = RunAudit("param used = 1;\nparam spare = 2 in [0, 3];\nlet dead = spare * d;\nused * d");
  const AuditWarning* p = Find(r, "unused-param");
  ASSERT_NE(p, nullptr);
  EXPECT_EQ(p->span.line, 2);
  EXPECT_EQ(p->span.col, 7);
  EXPECT_NE(p->message.find("'spare'"), std::string::npos);
  const AuditWarning* l = Find(r, "unused-let");
  ASSERT_NE(l, nullptr);
  EXPECT_EQ(l->span.line, 3);
}

TEST(Audit, NonFinitePointsAtTheOperation) {
  const auto r = RunAudit("let a = 1;\nlet inv = a / d;\noff_track ? -10 : inv * 0.1 + log(vx)");
  const AuditWarning* w = Find(r, "non-finite");
  ASSERT_NE(w, nullptr);
  EXPECT_EQ(w->span.line, 2);
  EXPECT_EQ(w->span.col, 13);  // the '/'
  EXPECT_NE(w->message.find("contains 0"), std::string::npos);
  EXPECT_FALSE(r.range.IsFinite());
  EXPECT_TRUE(Has(RunAudit("log(abs(psi))"), "non-finite"));
  EXPECT_TRUE(Has(RunAudit("sqrt(d)"), "non-finite"));
  EXPECT_TRUE(Has(RunAudit("tan(psi)"), "non-finite"));
  EXPECT_TRUE(Has(RunAudit("exp(t)"), "non-finite"));  // overflows at t = 1000
  EXPECT_FALSE(Has(RunAudit("sqrt(abs(d)) + log(vx) + 1 / (1 + d ^ 2)"), "non-finite"));
  // The arm that off_track switches off is not blamed for the other state.
  EXPECT_FALSE(Has(RunAudit("off_track ? -10 : log(w - abs(d) + 1)"), "non-finite"));
}

TEST(Audit, BoxFollowsTheEnvironment) {
  AuditBox fast;
  fast.v = 20;
  const auto r = RunAudit(ReadSpecFile("paper_r3.rwd"), fast);
  EXPECT_NEAR(r.in_lane.hi, 2.0, 1e-9);
  AuditBox bad;
  bad.dt = -1;
  auto report = Audit(MustCompile("d"), bad);
  ASSERT_FALSE(report);
  EXPECT_EQ(report.error().code, "invalid_box");
}

TEST(Audit, DependenciesAreAfterFolding) {
  const auto r = RunAudit("param k = 0;\nk * 0 + d");
  EXPECT_EQ(r.depends_on, VarBit(Var::kD));
}

}  // namespace
}  // namespace ra::reward
