// Forward-mode AD (Dual<N>, and Eigen's AutoDiffScalar through eigen_autodiff.h) agrees
// with central finite differences on random points, for every operator and function of
// the language, exact and smoothed.
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "common/rng.h"
#include "tests/reward/eigen_autodiff.h"
#include "tests/reward/test_util.h"

namespace ra::reward {
namespace {

using testing::MustCompile;
using testing::SampleVars;

constexpr std::array<Var, 3> kActive = {Var::kD, Var::kPsi, Var::kVx};

// Central difference of f along variable `var`, with a step relative to the value.
template <class F>
double CentralDifference(F f, StepVars s, Var var, double h) {
  const double x = s[var];
  s[var] = x + h;
  const double up = f(s);
  s[var] = x - h;
  const double down = f(s);
  return (up - down) / (2 * h);
}

struct Stats {
  int checked = 0;
  int skipped = 0;  // points within a step of a kink, where differences are meaningless
};

template <class F, class G>
void CheckGradient(const std::string& label, F value, G gradient, Stats& stats) {
  Rng rng(1234);
  for (int i = 0; i < 300; ++i) {
    StepVars s = SampleVars();
    s[Var::kD] = rng.Uniform(-1.5, 1.5);
    s[Var::kPsi] = rng.Uniform(-1.2, 1.2);
    s[Var::kVx] = rng.Uniform(0.5, 10);
    const std::array<double, 3> grad = gradient(s);
    if (!std::isfinite(value(s))) continue;
    for (int k = 0; k < 3; ++k) {
      const Var var = kActive[static_cast<std::size_t>(k)];
      const double h = 1e-6 * std::max(1.0, std::abs(s[var]));
      const double fd = CentralDifference(value, s, var, h);
      const double fd_half = CentralDifference(value, s, var, h / 2);
      // Two step sizes that disagree mean a kink (abs, min, max, clamp, sign) within
      // reach of the stencil: skip that point, but count it.
      if (std::abs(fd - fd_half) > 1e-5 * std::max(1.0, std::abs(fd))) {
        ++stats.skipped;
        continue;
      }
      ++stats.checked;
      const double ad = grad[static_cast<std::size_t>(k)];
      EXPECT_NEAR(ad, fd, 1e-6 * std::max(1.0, std::abs(fd)))
          << label << " d/d" << kVarNames[static_cast<std::size_t>(var)] << " at d=" << s[Var::kD]
          << " psi=" << s[Var::kPsi] << " vx=" << s[Var::kVx];
    }
  }
}

const std::vector<std::string>& Expressions() {
  static const std::vector<std::string> kExprs = {
      "-d", "d + psi", "d - psi", "d * psi", "d / vx", "vx ^ d", "d ^ 2", "d ^ 3",
      "abs(d)", "sqrt(vx)", "exp(d)", "log(vx)", "sin(psi)", "cos(psi)", "tan(psi)",
      "tanh(d)", "atan(d * 3)", "atan2(d, psi)", "atan2(psi, -vx)", "min(d, psi)",
      "max(d, psi)", "clamp(d, -0.5, psi)", "pow(vx, d)", "pow(vx, 1.5)", "sign(d) * psi",
      "hypot(d, psi)", "d < psi ? d * vx : psi ^ 2",
      // paper reward 3, in lane
      "param lambda = 1.0 in [0, 5];\nparam eta = 0.1;\nlet along = vx * cos(psi);\n"
      "off_track ? -10 : (along - lambda * abs(d)) * eta",
  };
  return kExprs;
}

TEST(AutoDiff, DualMatchesCentralDifferencesForEveryFunction) {
  Stats stats;
  for (const std::string& src : Expressions()) {
    const auto r = MustCompile(src);
    CheckGradient(
        src, [&](const StepVars& s) { return r.Evaluate(s); },
        [&](const StepVars& s) {
          const Dual<3> out = r.EvaluateAs(SeedDuals<3>(s, kActive));
          EXPECT_EQ(out.v, r.Evaluate(s)) << src;  // the value is the double evaluation
          return std::array<double, 3>{out.d[0], out.d[1], out.d[2]};
        },
        stats);
    // The smoothed in-lane program is differentiated just as exactly.
    CheckGradient(
        src + " [in lane]", [&](const StepVars& s) { return r.EvaluateInLane(s.values); },
        [&](const StepVars& s) {
          const Dual<3> out = r.EvaluateInLane(SeedDuals<3>(s, kActive));
          return std::array<double, 3>{out.d[0], out.d[1], out.d[2]};
        },
        stats);
  }
  EXPECT_GT(stats.checked, 40000);
  EXPECT_LT(stats.skipped, stats.checked / 100);
}

TEST(AutoDiff, EigenAutoDiffAgreesWithDual) {
  for (const std::string& src : Expressions()) {
    const auto r = MustCompile(src);
    Rng rng(99);
    for (int i = 0; i < 50; ++i) {
      StepVars s = SampleVars();
      s[Var::kD] = rng.Uniform(-1.5, 1.5);
      s[Var::kPsi] = rng.Uniform(-1.2, 1.2);
      std::array<EigenAD<3>, kNumVars> x;
      for (int v = 0; v < kNumVars; ++v) x[static_cast<std::size_t>(v)] = EigenAD<3>(s.values[static_cast<std::size_t>(v)]);
      for (int k = 0; k < 3; ++k) {
        const auto v = static_cast<std::size_t>(kActive[static_cast<std::size_t>(k)]);
        x[v] = EigenAD<3>(s.values[v], 3, k);
      }
      const EigenAD<3> e = r.EvaluateAs(x);
      const Dual<3> dual = r.EvaluateAs(SeedDuals<3>(s, kActive));
      if (!std::isfinite(dual.v)) continue;
      EXPECT_EQ(e.value(), dual.v) << src;
      for (int k = 0; k < 3; ++k) EXPECT_NEAR(e.derivatives()[k], dual.d[static_cast<std::size_t>(k)], 1e-12) << src;
    }
  }
}

TEST(AutoDiff, InactiveVariablesHaveNoDerivative) {
  const auto r = MustCompile("d * kappa + t");
  const Dual<1> out = r.EvaluateAs(SeedDuals<1>(SampleVars(), {Var::kD}));
  EXPECT_DOUBLE_EQ(out.d[0], SampleVars()[Var::kKappa]);
}

}  // namespace
}  // namespace ra::reward
