#include "reward/dsl_trig.h"

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <numbers>

#include <gtest/gtest.h>

#include "reward/batch_evaluator.h"
#include "reward/compiled_reward.h"

namespace ra::reward {
namespace {

// Distance in units in the last place between two doubles of the same sign.
std::int64_t Ulps(double a, double b) {
  std::int64_t ia, ib;
  std::memcpy(&ia, &a, sizeof a);
  std::memcpy(&ib, &b, sizeof b);
  return ia > ib ? ia - ib : ib - ia;
}

TEST(DslTrig, WithinTwoUlpOfLibmWhereThePolynomialRuns) {
  std::int64_t worst_cos = 0, worst_sin = 0;
  const int n = 200001;
  for (int i = 0; i < n; ++i) {
    const double x = -kTrigPolyLimit + 2 * kTrigPolyLimit * i / (n - 1);
    worst_cos = std::max(worst_cos, Ulps(PolyCos(x), std::cos(x)));
    if (x != 0) worst_sin = std::max(worst_sin, Ulps(PolySin(x), std::sin(x)));
  }
  EXPECT_LE(worst_cos, 2);
  EXPECT_LE(worst_sin, 2);
  EXPECT_EQ(PolyCos(0.0), 1.0);
  EXPECT_EQ(PolySin(0.0), 0.0);
  EXPECT_EQ(PolySin(1e-300), 1e-300);
}

TEST(DslTrig, LibmOutsideThePolynomialsRangeAndForNonFiniteInputs) {
  for (double x : {0.7854, -1.0, 2.5, 100.0, -1e6}) {
    EXPECT_EQ(DslCos(x), std::cos(x)) << x;
    EXPECT_EQ(DslSin(x), std::sin(x)) << x;
  }
  EXPECT_TRUE(std::isnan(DslCos(std::numeric_limits<double>::quiet_NaN())));
  EXPECT_TRUE(std::isnan(DslCos(INFINITY)));
  EXPECT_TRUE(std::isnan(DslSin(-INFINITY)));
}

TEST(DslTrig, BatchGivesTheScalarBitsWhetherOrNotEveryLaneIsSmall) {
  auto fn = Compile("cos(psi) + 2 * sin(delta)");
  ASSERT_TRUE(fn.has_value()) << fn.error().message;
  // Lanes below the limit only, then one lane beyond it (the batch then takes libm's path
  // per lane where the scalar evaluator would).
  for (double big : {0.5, 3.0}) {
    StepVars vars[kBatchLanes];
    for (int l = 0; l < kBatchLanes; ++l) {
      vars[l][Var::kPsi] = -0.7 + 0.19 * l;
      vars[l][Var::kDelta] = 0.05 * l - 0.2;
    }
    vars[3][Var::kPsi] = big;
    double out[kBatchLanes];
    fn->EvaluateBatch(vars, kBatchLanes, out);
    for (int l = 0; l < kBatchLanes; ++l) EXPECT_EQ(out[l], fn->Evaluate(vars[l])) << l << " " << big;
  }
}

}  // namespace
}  // namespace ra::reward
