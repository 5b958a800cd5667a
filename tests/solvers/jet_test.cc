// Jet<N> against closed-form derivatives and central finite differences.
#include <cmath>

#include <gtest/gtest.h>

#include "reward/compiled_reward.h"
#include "sim/bicycle.h"
#include "solvers/jet.h"
#include "solvers/jet_reward_ops.h"

namespace ra::solvers {
namespace {

using J = Jet<2>;

// f(a, b) as a generic function, for finite differences on double.
template <class S>
S Mixed(const S& a, const S& b) {
  using std::atan2;
  using std::exp;
  using std::sin;
  using std::sqrt;
  return sin(a * b) + atan2(a, b + 3.0) * exp(0.3 * a) + sqrt(a * a + b * b + 1.0) / (b + 4.0) +
         AtanOverX(0.5 * a);
}

TEST(JetTest, GradientAndHessianMatchFiniteDifferences) {
  const double a = 0.7, b = -0.4, h = 1e-4;
  const J r = Mixed(J::Variable(a, 0), J::Variable(b, 1));
  EXPECT_NEAR(r.v, Mixed(a, b), 1e-15);
  const double ga = (Mixed(a + h, b) - Mixed(a - h, b)) / (2 * h);
  const double gb = (Mixed(a, b + h) - Mixed(a, b - h)) / (2 * h);
  EXPECT_NEAR(r.g[0], ga, 1e-7);
  EXPECT_NEAR(r.g[1], gb, 1e-7);
  const double haa = (Mixed(a + h, b) - 2 * Mixed(a, b) + Mixed(a - h, b)) / (h * h);
  const double hbb = (Mixed(a, b + h) - 2 * Mixed(a, b) + Mixed(a, b - h)) / (h * h);
  const double hab = (Mixed(a + h, b + h) - Mixed(a + h, b - h) - Mixed(a - h, b + h) +
                      Mixed(a - h, b - h)) / (4 * h * h);
  EXPECT_NEAR(r.h[J::H(0, 0)], haa, 1e-5);
  EXPECT_NEAR(r.h[J::H(1, 0)], hab, 1e-5);
  EXPECT_NEAR(r.h[J::H(1, 1)], hbb, 1e-5);
}

TEST(JetTest, PowWithConstantExponentAcceptsNegativeBase) {
  const J r = pow(J::Variable(-2.0, 0), J(3.0));
  EXPECT_DOUBLE_EQ(r.v, -8.0);
  EXPECT_DOUBLE_EQ(r.g[0], 12.0);
  EXPECT_DOUBLE_EQ(r.h[0], -12.0);
}

TEST(JetTest, BicycleStepDerivativesMatchFiniteDifferences) {
  const sim::BicycleParams p{10.0, 1.2, 1.6, 0.1};
  auto step = [&](double theta, double delta) {
    return sim::BicycleStep(sim::BicycleState<double>{1.0, 2.0, theta}, delta, p);
  };
  for (double delta : {0.0, 1e-5, 0.2, -0.45}) {
    const double theta = 0.3, h = 1e-5;
    const auto r = sim::BicycleStep(sim::BicycleState<J>{J(1.0), J(2.0), J::Variable(theta, 0)},
                                    J::Variable(delta, 1), p);
    EXPECT_NEAR(r.x.v, step(theta, delta).x, 1e-14);
    const double gx = (step(theta, delta + h).x - step(theta, delta - h).x) / (2 * h);
    const double gy = (step(theta, delta + h).y - step(theta, delta - h).y) / (2 * h);
    const double hy = (step(theta, delta + h).y - 2 * step(theta, delta).y +
                       step(theta, delta - h).y) / (h * h);
    EXPECT_NEAR(r.x.g[1], gx, 1e-8);
    EXPECT_NEAR(r.y.g[1], gy, 1e-8);
    EXPECT_NEAR(r.y.h[J::H(1, 1)], hy, 2e-4);
  }
}

TEST(JetTest, RewardEvaluatesOverJets) {
  auto reward = reward::Compile("param lambda = 1.0 in [0, 5];\n"
                                "off_track ? -10 : (vx * cos(psi) - lambda * abs(d)) * 0.1");
  ASSERT_TRUE(reward.has_value()) << reward.error().message;
  std::array<J, reward::kNumVars> v;
  v.fill(J(0.0));
  v[static_cast<std::size_t>(reward::Var::kVx)] = J(10.0);
  v[static_cast<std::size_t>(reward::Var::kD)] = J::Variable(0.3, 0);
  v[static_cast<std::size_t>(reward::Var::kPsi)] = J::Variable(0.1, 1);
  const J r = reward->EvaluateInLane<J>(v);
  // Smoothed |d| = sqrt(d² + ε²): value and slope within ε of the exact ones.
  EXPECT_NEAR(r.v, (10 * std::cos(0.1) - 0.3) * 0.1, 1e-5);
  EXPECT_NEAR(r.g[0], -0.1, 1e-5);
  EXPECT_NEAR(r.g[1], -std::sin(0.1), 1e-9);
  EXPECT_NEAR(r.h[J::H(1, 1)], -std::cos(0.1), 1e-9);
}

}  // namespace
}  // namespace ra::solvers
