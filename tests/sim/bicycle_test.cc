#include "sim/bicycle.h"

#include <cmath>

#include <gtest/gtest.h>

namespace ra::sim {
namespace {

const BicycleParams kParams{10.0, 1.2, 1.6, 0.1};

TEST(Bicycle, StraightLineAdvancesVdtPerStep) {
  BicycleState<double> s{1.0, 2.0, 0.3};
  for (int n = 1; n <= 200; ++n) {
    s = BicycleStep(s, 0.0, kParams);
    EXPECT_NEAR(s.x, 1.0 + n * 1.0 * std::cos(0.3), 1e-9);
    EXPECT_NEAR(s.y, 2.0 + n * 1.0 * std::sin(0.3), 1e-9);
    EXPECT_DOUBLE_EQ(s.theta, 0.3);
  }
}

TEST(Bicycle, ConstantSteeringTracesCircleOfRadiusLrOverSinBeta) {
  for (double delta : {0.05, 0.2, -0.35, 0.5}) {
    const double beta = std::atan(1.6 / 2.8 * std::tan(delta));
    const double signed_radius = 1.6 / std::sin(beta);  // > 0 turning left
    // The centre lies perpendicular to the initial velocity direction θ + β = β.
    const double center_x = -std::sin(beta) * signed_radius;
    const double center_y = std::cos(beta) * signed_radius;
    BicycleState<double> s{0, 0, 0};
    for (int n = 0; n < 300; ++n) {
      s = BicycleStep(s, delta, kParams);
      const double r = std::hypot(s.x - center_x, s.y - center_y);
      ASSERT_NEAR(r / std::abs(signed_radius), 1.0, 1e-6) << "delta " << delta << " step " << n;
    }
  }
}

TEST(Bicycle, SincIsSmoothAcrossTheTaylorBranch) {
  EXPECT_NEAR(Sinc(0.0), 1.0, 1e-16);
  EXPECT_NEAR(Sinc(0.999e-3), std::sin(0.999e-3) / 0.999e-3, 1e-15);
  EXPECT_NEAR(Sinc(1.001e-3), std::sin(1.001e-3) / 1.001e-3, 1e-15);
}

}  // namespace
}  // namespace ra::sim
