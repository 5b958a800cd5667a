// Interval evaluation encloses every sampled value: for each function of the language
// and for random expressions, 10 000 random states of the audit's box never fall outside
// the computed range.
#include <cmath>
#include <numbers>
#include <string>

#include <gtest/gtest.h>

#include "common/rng.h"
#include "reward/audit.h"
#include "tests/reward/test_util.h"

namespace ra::reward {
namespace {

using testing::MustCompile;

StepVars SampleInBox(const std::array<Interval, kNumVars>& box, Rng& rng) {
  StepVars s;
  for (int i = 0; i < kNumVars; ++i) {
    const Interval& b = box[static_cast<std::size_t>(i)];
    s.values[static_cast<std::size_t>(i)] =
        IsBoolVar(static_cast<Var>(i)) ? std::round(rng.Uniform(b.lo, b.hi)) : rng.Uniform(b.lo, b.hi);
  }
  // Hit the corners now and then: interval bugs hide at the edges.
  if (rng.Below(8) == 0) {
    for (Var v : {Var::kD, Var::kPsi, Var::kVx}) {
      const Interval& b = box[static_cast<std::size_t>(v)];
      s[v] = rng.Below(2) ? b.lo : b.hi;
    }
  }
  return s;
}

bool HasNonFiniteWarning(const CompiledReward& r) {
  auto report = Audit(r);
  if (!report) return false;
  for (const auto& w : report->warnings) {
    if (w.code == "non-finite") return true;
  }
  return false;
}

// Returns the number of samples that were finite (and checked).
int CheckEnclosure(const std::string& src, int samples, std::uint64_t seed) {
  const auto r = MustCompile(src);
  Rng rng(seed);
  int finite = 0;
  bool saw_non_finite = false;
  for (int side : {0, 1, -1}) {
    const auto box = StateBox(AuditBox{}, side);
    const Interval range = r.EvaluateAs(box);
    for (int i = 0; i < samples / 3; ++i) {
      const StepVars s = SampleInBox(box, rng);
      const double v = r.Evaluate(s);
      if (!std::isfinite(v)) {
        saw_non_finite = true;
        continue;
      }
      ++finite;
      if (!range.Contains(v)) {
        ADD_FAILURE() << src << ": " << v << " outside [" << range.lo << ", " << range.hi
                      << "] at d=" << s[Var::kD] << " psi=" << s[Var::kPsi] << " vx=" << s[Var::kVx];
        return finite;
      }
    }
  }
  if (saw_non_finite) {
    EXPECT_TRUE(HasNonFiniteWarning(r)) << src << " produced inf/NaN unflagged";
  }
  return finite;
}

TEST(IntervalEval, EnclosesSamplesForEveryFunction) {
  const std::vector<std::string> exprs = {
      "-d", "d + psi", "d - vy", "d * psi", "d / vx", "psi / d", "vx ^ d", "d ^ 2", "d ^ 3",
      "d ^ -2", "abs(d)", "sqrt(vx - 9.9)", "sqrt(abs(d))", "exp(psi)", "log(abs(d))",
      "log(vx)", "sin(psi)", "cos(psi)", "sin(psi * 3)", "cos(delta + 1)", "tan(psi)",
      "tan(delta)", "tanh(d)", "atan(d)", "atan2(d, psi)", "atan2(vy, vx)", "atan2(d, -vx)",
      "min(d, psi)", "max(d, psi)", "clamp(d, -0.5, psi)", "pow(vx, d)", "pow(d, 0.5)",
      "pow(abs(d), psi)", "sign(d)", "hypot(d, psi)", "d < psi ? d : psi",
      "off_track ? -10 : d", "truncated ? 1 : d", "d == 0 ? 1 : 2", "!(d > 0) || psi < 0 ? 1 : 0",
      "progress * cos(look3) - kappa * t / 1000 + w", "ddelta * delta + v",
  };
  for (const std::string& e : exprs) EXPECT_GT(CheckEnclosure(e, 10000, 42), 0) << e;
}

// Random expression trees over the variables and every function.
std::string RandomExpr(Rng& rng, int depth) {
  static const char* kLeaves[] = {"d", "psi", "vx", "vy", "delta", "kappa", "progress",
                                  "look1", "w", "0.5", "2", "-1.5", "0"};
  static const char* kUnary[] = {"abs", "sqrt", "exp", "log", "sin", "cos", "tan",
                                 "tanh", "atan", "sign", "-"};
  static const char* kBinary[] = {"+", "-", "*", "/", "^", "atan2", "min", "max", "pow", "hypot"};
  if (depth == 0 || rng.Below(4) == 0) return kLeaves[rng.Below(13)];
  switch (rng.Below(4)) {
    case 0: {
      const std::string f = kUnary[rng.Below(11)];
      return f == "-" ? "-(" + RandomExpr(rng, depth - 1) + ")" : f + "(" + RandomExpr(rng, depth - 1) + ")";
    }
    case 1: {
      const std::string op = kBinary[rng.Below(10)];
      const std::string a = RandomExpr(rng, depth - 1), b = RandomExpr(rng, depth - 1);
      if (op.size() == 1) return "(" + a + ") " + op + " (" + b + ")";
      return op + "(" + a + ", " + b + ")";
    }
    case 2:
      return "clamp(" + RandomExpr(rng, depth - 1) + ", -1, " + RandomExpr(rng, depth - 1) + ")";
    default:
      return "(" + RandomExpr(rng, depth - 1) + ") < (" + RandomExpr(rng, depth - 1) + ") ? (" +
             RandomExpr(rng, depth - 1) + ") : (" + RandomExpr(rng, depth - 1) + ")";
  }
}

TEST(IntervalEval, EnclosesSamplesForRandomExpressions) {
  Rng rng(2024);
  for (int i = 0; i < 300; ++i) {
    const std::string e = RandomExpr(rng, 4);
    CheckEnclosure(e, 600, static_cast<std::uint64_t>(i));
    if (::testing::Test::HasFailure()) break;
  }
}

TEST(IntervalEval, KnownRangesAreTight) {
  constexpr double kPi = std::numbers::pi;
  const auto near = [](Interval got, double lo, double hi) {
    EXPECT_NEAR(got.lo, lo, 1e-12);
    EXPECT_NEAR(got.hi, hi, 1e-12);
  };
  near(interval::Cos({-kPi, kPi}), -1, 1);
  near(interval::Cos({0.1, 0.2}), std::cos(0.2), std::cos(0.1));
  near(interval::Sin({-0.5, 2.0}), std::sin(-0.5), 1);
  near(interval::Sqr({-2, 1}), 0, 4);
  near(interval::Abs({-3, 1}), 0, 3);
  near(interval::Atan2({1, 2}, {1, 2}), std::atan2(1, 2), std::atan2(2, 1));
  EXPECT_FALSE(interval::Tan({1.0, 2.0}).IsFinite());  // pi/2 inside
  EXPECT_FALSE(interval::Div({1, 1}, {-1, 1}).IsFinite());
  EXPECT_FALSE(interval::Log({-1, 1}).IsFinite());
  near(interval::Pow({-2, 3}, Interval(2.0)), 0, 9);
  near(interval::Pow({-2, 3}, Interval(3.0)), -8, 27);
  near(interval::Select({0, 1}, {1, 2}, {5, 6}), 1, 6);
  near(interval::Select({1, 1}, {1, 2}, {5, 6}), 1, 2);
  // The paper reward 3 in lane: (vx cos psi - |d|) * 0.1 with vx <= 10, |d| <= 1.5.
  const auto r3 = MustCompile(testing::ReadSpecFile("paper_r3.rwd"));
  const Interval in = r3.EvaluateAs(StateBox(AuditBox{}, 0));
  EXPECT_NEAR(in.hi, 1.0, 1e-9);
  EXPECT_NEAR(in.lo, -1.15, 1e-9);
}

}  // namespace
}  // namespace ra::reward
