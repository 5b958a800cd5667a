// Semantics of the language: precedence, associativity, every operator and function,
// constant folding, lets, and the in-lane smoothed program.
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "common/rng.h"
#include "reward/builtins.h"
#include "tests/reward/test_util.h"

namespace ra::reward {
namespace {

using testing::MustCompile;
using testing::SampleVars;

double Eval(std::string_view src, const StepVars& s = SampleVars()) {
  return MustCompile(src).Evaluate(s);
}

TEST(Language, PrecedenceAndAssociativity) {
  EXPECT_EQ(Eval("1 + 2 * 3"), 7);
  EXPECT_EQ(Eval("(1 + 2) * 3"), 9);
  EXPECT_EQ(Eval("10 - 4 - 3"), 3);          // left-associative
  EXPECT_EQ(Eval("24 / 4 / 2"), 3);
  EXPECT_EQ(Eval("2 ^ 3 ^ 2"), 512);         // right-associative
  EXPECT_EQ(Eval("-2 ^ 2"), -4);             // -(2^2), as in mathematics
  EXPECT_EQ(Eval("2 ^ -1"), 0.5);            // the exponent may carry a sign
  EXPECT_EQ(Eval("(-2) ^ 2"), 4);
  EXPECT_EQ(Eval("- - 3"), 3);
  EXPECT_EQ(Eval("1 < 2 && 3 < 4 || 1 > 2 ? 5 : 6"), 5);
  EXPECT_EQ(Eval("1 > 2 ? 1 : 2 > 1 ? 3 : 4"), 3);  // ?: nests to the right
  EXPECT_EQ(Eval("!(1 < 2) ? 1 : 0"), 0);
  EXPECT_EQ(Eval("1 == 1 && 2 != 3 && 2 <= 2 && 3 >= 2 ? 1 : 0"), 1);
  EXPECT_EQ(Eval("off_track == truncated ? 1 : 0"), 1);  // bool == bool is allowed
  EXPECT_DOUBLE_EQ(Eval("1.5e2 + 2E-1 + 0.25"), 150.45);
  EXPECT_EQ(Eval("d;"), SampleVars()[Var::kD]);  // a trailing ';' is tolerated
}

TEST(Language, EveryFunctionMatchesTheStandardLibrary) {
  const StepVars s = SampleVars();
  const double d = s[Var::kD], psi = s[Var::kPsi];
  EXPECT_EQ(Eval("abs(psi)"), std::abs(psi));
  EXPECT_EQ(Eval("sqrt(vx)"), std::sqrt(s[Var::kVx]));
  EXPECT_EQ(Eval("exp(d)"), std::exp(d));
  EXPECT_EQ(Eval("log(vx)"), std::log(s[Var::kVx]));
  EXPECT_EQ(Eval("sin(psi)"), std::sin(psi));
  EXPECT_EQ(Eval("cos(psi)"), std::cos(psi));
  EXPECT_EQ(Eval("tan(psi)"), std::tan(psi));
  EXPECT_EQ(Eval("tanh(d)"), std::tanh(d));
  EXPECT_EQ(Eval("atan(d)"), std::atan(d));
  EXPECT_EQ(Eval("atan2(d, psi)"), std::atan2(d, psi));
  EXPECT_EQ(Eval("min(d, psi)"), psi);
  EXPECT_EQ(Eval("max(d, psi)"), d);
  EXPECT_EQ(Eval("clamp(d, -0.1, 0.1)"), 0.1);
  EXPECT_EQ(Eval("clamp(psi, -0.1, 0.1)"), -0.1);
  EXPECT_EQ(Eval("clamp(d, 1, 0)"), 0);  // lo > hi: min(max(x, lo), hi) = hi
  EXPECT_EQ(Eval("pow(vx, d)"), std::pow(s[Var::kVx], d));
  EXPECT_EQ(Eval("pow(psi, 2)"), psi * psi);
  EXPECT_EQ(Eval("sign(psi) + 10 * sign(d) + 100 * sign(0)"), 9);
  EXPECT_EQ(Eval("hypot(d, psi)"), std::hypot(d, psi));
  EXPECT_EQ(Eval("d ^ 2"), d * d);
  EXPECT_EQ(Eval("psi ^ 3"), std::pow(psi, 3));
  EXPECT_EQ(Builtins().size(), 16u);
}

TEST(Language, EveryVariableIsReadable) {
  StepVars s;
  for (int i = 0; i < kNumVars; ++i) s.values[static_cast<std::size_t>(i)] = 1.0 + i;
  s[Var::kOffTrack] = 1;
  s[Var::kTruncated] = 0;
  for (int i = 0; i < kNumVars; ++i) {
    const auto v = static_cast<Var>(i);
    const std::string name(kVarNames[static_cast<std::size_t>(i)]);
    const std::string src = IsBoolVar(v) ? name + " ? 1 : 0" : name;
    const auto r = MustCompile(src);
    EXPECT_EQ(r.Evaluate(s), IsBoolVar(v) ? s[v] : 1.0 + i) << name;
    EXPECT_EQ(r.UsedVariables(), VarBit(v)) << name;
  }
}

TEST(Language, NanAndInfinityPropagateInsteadOfCrashing) {
  StepVars s = SampleVars();
  s[Var::kD] = 0;
  EXPECT_TRUE(std::isinf(Eval("1 / d", s)));
  EXPECT_TRUE(std::isnan(Eval("sqrt(d - 1)", s)));
  EXPECT_TRUE(std::isnan(Eval("min(sqrt(d - 1), 3)", s)));  // min/max propagate NaN
  EXPECT_TRUE(std::isnan(Eval("max(3, log(d - 1))", s)));
}

TEST(Language, ConstantsFoldAndLetsAreComputedOnce) {
  const auto r = MustCompile("param k = 2;\nlet two = k * 1;\nlet sq = (d * two) ^ 2;\nsq + sq + cos(0)");
  // (d*2) -> sqr -> add(sq, sq) -> + 1: four instructions, no re-computation of sq.
  EXPECT_EQ(r.InstructionCount(), 4);
  const double d = SampleVars()[Var::kD];
  EXPECT_DOUBLE_EQ(r.Evaluate(SampleVars()), 2 * (2 * d) * (2 * d) + 1);
  EXPECT_EQ(MustCompile("off_track ? 1 + 2 * 3 : 8").InstructionCount(), 1);  // one select
  EXPECT_EQ(MustCompile("1 < 2 ? d : psi").UsedVariables(), VarBit(Var::kD));
  EXPECT_EQ(MustCompile("let unused = exp(psi);\nd").UsedVariables(), VarBit(Var::kD));
  // 1/0 is not folded (it stays visible to the audit) but still evaluates to inf.
  EXPECT_TRUE(std::isinf(Eval("1 / 0")));
}

TEST(Language, ParamsExposeNameValueAndRange) {
  const auto r = MustCompile("param a = 1 in [0, 2];\nparam b = -3;\na * b", {{"a", 1.5}});
  ASSERT_EQ(r.Params().size(), 2u);
  EXPECT_EQ(r.Params()[0].name, "a");
  EXPECT_EQ(r.Params()[0].value, 1.5);
  EXPECT_EQ(r.Params()[0].lo, 0);
  EXPECT_EQ(r.Params()[0].hi, 2);
  EXPECT_TRUE(r.Params()[0].has_range);
  EXPECT_FALSE(r.Params()[1].has_range);
  EXPECT_TRUE(std::isinf(r.Params()[1].lo));
  EXPECT_EQ(r.Evaluate(SampleVars()), -4.5);
  EXPECT_EQ(r.Params()[0].span.line, 1);
  EXPECT_EQ(r.Params()[0].span.col, 7);
  EXPECT_GT(r.NodeCount(), 0);
}

TEST(Language, InLaneProgramFixesFlagsAndSmoothsWithinEpsilon) {
  const auto r = MustCompile("off_track || truncated ? -10 : abs(d) + max(psi, 0) - min(d, 0) + "
                             "sign(psi) + clamp(d, -1, 1)");
  const double eps = r.SmoothEpsilon();
  EXPECT_EQ(eps, 1e-3);
  EXPECT_EQ(r.InLaneVariables() & (VarBit(Var::kOffTrack) | VarBit(Var::kTruncated)), 0u);
  Rng rng(7);
  for (int i = 0; i < 1000; ++i) {
    StepVars s = SampleVars();
    s[Var::kD] = rng.Uniform(-1.5, 1.5);
    s[Var::kPsi] = rng.Uniform(-1, 1);
    s[Var::kOffTrack] = 1;  // ignored by the in-lane program
    StepVars exact_in = s;
    exact_in[Var::kOffTrack] = 0;
    const double exact = r.Evaluate(exact_in);
    const double smooth = r.EvaluateInLane(s.values);
    // abs, max, min, clamp differ by <= eps each (clamp twice); sign by up to 1 near 0.
    const double sign_gap = std::abs(s[Var::kPsi]) > 0.1 ? 1e-4 : 1.0;
    EXPECT_NEAR(smooth, exact, 5 * eps + sign_gap);
  }
  auto tight = Compile("abs(d)", {}, CompileOptions{1e-6});
  ASSERT_TRUE(tight);
  StepVars z = SampleVars();
  z[Var::kD] = 0;
  EXPECT_NEAR(tight->EvaluateInLane(z.values), 1e-6, 1e-12);
  EXPECT_FALSE(Compile("d", {}, CompileOptions{0.0}).has_value());
}

}  // namespace
}  // namespace ra::reward
