// Each paper reward compiles and equals its formula (paper Eqs. 3-7) computed directly.
#include <cmath>

#include <gtest/gtest.h>

#include "tests/reward/test_util.h"

namespace ra::reward {
namespace {

using testing::MustCompile;
using testing::ReadSpecFile;
using testing::SampleVars;

std::vector<StepVars> HandPicked() {
  std::vector<StepVars> out;
  StepVars s = SampleVars();
  out.push_back(s);
  s[Var::kD] = -1.2;
  s[Var::kPsi] = 0.7;
  out.push_back(s);
  s[Var::kD] = 0;
  s[Var::kPsi] = 0;
  out.push_back(s);
  s[Var::kD] = 1.7;  // just left the lane
  s[Var::kPsi] = -0.4;
  s[Var::kOffTrack] = 1;
  out.push_back(s);
  s[Var::kD] = -0.5;
  s[Var::kPsi] = 3.0;  // facing backwards
  s[Var::kOffTrack] = 0;
  out.push_back(s);
  return out;
}

TEST(PaperSpecs, R1MatchesEquation3) {
  const auto r = MustCompile(ReadSpecFile("paper_r1.rwd"));
  for (const StepVars& s : HandPicked()) {
    const double raw = std::cos(s[Var::kPsi]) - std::abs(s[Var::kD]);
    EXPECT_DOUBLE_EQ(r.Evaluate(s), raw > 0 ? raw : 0.0);
  }
}

TEST(PaperSpecs, R2MatchesEquation4) {
  const auto r = MustCompile(ReadSpecFile("paper_r2.rwd"));
  for (const StepVars& s : HandPicked()) {
    const double vx = s[Var::kVx], psi = s[Var::kPsi], d = s[Var::kD];
    const double want = s.Flag(Var::kOffTrack)
                            ? -200.0
                            : vx * std::cos(psi) - vx * std::sin(std::abs(psi)) - vx * std::abs(d);
    EXPECT_DOUBLE_EQ(r.Evaluate(s), want);
  }
}

TEST(PaperSpecs, R3MatchesEquation5WithOurParameters) {
  const auto r = MustCompile(ReadSpecFile("paper_r3.rwd"));
  ASSERT_EQ(r.Params().size(), 3u);
  EXPECT_EQ(r.Params()[0].name, "lambda");
  EXPECT_EQ(r.Params()[1].name, "eta");
  EXPECT_EQ(r.Params()[2].name, "p0");
  for (const StepVars& s : HandPicked()) {
    const double want = s.Flag(Var::kOffTrack)
                            ? -10.0
                            : (s[Var::kVx] * std::cos(s[Var::kPsi]) - 1.0 * std::abs(s[Var::kD])) * 0.1;
    EXPECT_NEAR(r.Evaluate(s), want, 1e-15);
  }
  // Overrides replace the declared values.
  const auto tuned = MustCompile(ReadSpecFile("paper_r3.rwd"), {{"lambda", 2.5}, {"p0", -50}});
  for (const StepVars& s : HandPicked()) {
    const double want = s.Flag(Var::kOffTrack)
                            ? -50.0
                            : (s[Var::kVx] * std::cos(s[Var::kPsi]) - 2.5 * std::abs(s[Var::kD])) * 0.1;
    EXPECT_NEAR(tuned.Evaluate(s), want, 1e-15);
  }
}

TEST(PaperSpecs, R4AndR5MatchEquations6And7) {
  const auto r4 = MustCompile(ReadSpecFile("paper_r4.rwd"));
  const auto r5 = MustCompile(ReadSpecFile("paper_r5.rwd"));
  for (const StepVars& s : HandPicked()) {
    EXPECT_EQ(r4.Evaluate(s), s.Flag(Var::kOffTrack) ? 0.0 : 1.0);
    EXPECT_EQ(r5.Evaluate(s), s.Flag(Var::kOffTrack) ? -1.0 : 1.0);
  }
}

TEST(PaperSpecs, UsedVariablesAreExactlyTheOnesRead) {
  const auto r3 = MustCompile(ReadSpecFile("paper_r3.rwd"));
  EXPECT_EQ(r3.UsedVariables(),
            VarBit(Var::kD) | VarBit(Var::kPsi) | VarBit(Var::kVx) | VarBit(Var::kOffTrack));
  EXPECT_EQ(r3.InLaneVariables(), VarBit(Var::kD) | VarBit(Var::kPsi) | VarBit(Var::kVx));
  const auto r4 = MustCompile(ReadSpecFile("paper_r4.rwd"));
  EXPECT_EQ(r4.UsedVariables(), VarBit(Var::kOffTrack));
  EXPECT_EQ(r4.InLaneVariables(), 0u);
  EXPECT_EQ(r4.EvaluateInLane(SampleVars().values), 1.0);
}

}  // namespace
}  // namespace ra::reward
