#include "experiments/ranking_agreement/kendall.h"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

namespace ra::experiments {
namespace {

TEST(Kendall, IdenticalAndReversedOrders) {
  const std::vector<double> x = {5, 4, 3, 2, 1};
  const std::vector<double> rev = {1, 2, 3, 4, 5};
  EXPECT_DOUBLE_EQ(Kendall(x, x).tau_b, 1.0);
  EXPECT_EQ(Kendall(x, x).concordant, 10);
  EXPECT_DOUBLE_EQ(Kendall(x, rev).tau_b, -1.0);
  EXPECT_EQ(Kendall(x, rev).discordant, 10);
}

TEST(Kendall, OneSwapOfFive) {
  // One adjacent swap: 9 concordant, 1 discordant pair → τ = 0.8.
  const KendallTau k = Kendall(std::vector<double>{1, 2, 3, 4, 5}, std::vector<double>{2, 1, 3, 4, 5});
  EXPECT_EQ(k.concordant, 9);
  EXPECT_EQ(k.discordant, 1);
  EXPECT_DOUBLE_EQ(k.tau_b, 0.8);
}

TEST(Kendall, TieCorrectionMatchesTheTextbookValue) {
  // x has one tied pair, y none: τ-b = (C − D) / sqrt((10 − 1)(10 − 0)).
  const KendallTau k = Kendall(std::vector<double>{1, 1, 2, 3, 4}, std::vector<double>{1, 2, 3, 4, 5});
  EXPECT_EQ(k.ties_x, 1);
  EXPECT_EQ(k.concordant, 9);
  EXPECT_NEAR(k.tau_b, 9.0 / std::sqrt(90.0), 1e-15);
}

TEST(Kendall, UndefinedWhenOneSideIsConstant) {
  EXPECT_TRUE(std::isnan(Kendall(std::vector<double>{7, 7, 7}, std::vector<double>{1, 2, 3}).tau_b));
}

TEST(Kendall, TauBOfOrdersAndTies) {
  const std::vector<double> a = {1, 2, 3, 4, 5};
  const std::vector<double> rev = {5, 4, 3, 2, 1};
  const std::vector<double> one_swap = {2, 1, 3, 4, 5};
  EXPECT_DOUBLE_EQ(Kendall(a, a).tau_b, 1.0);
  EXPECT_DOUBLE_EQ(Kendall(a, rev).tau_b, -1.0);
  EXPECT_DOUBLE_EQ(Kendall(a, one_swap).tau_b, 0.8);  // 9 concordant, 1 discordant of 10
  // Ties: y = {1, 1, 2}: pairs (0,1) tied in y; C = 2, D = 0; τ_b = 2 / sqrt(3·2).
  const std::vector<double> x3 = {1, 2, 3}, y3 = {1, 1, 2};
  EXPECT_NEAR(Kendall(x3, y3).tau_b, 2.0 / std::sqrt(6.0), 1e-12);
  const std::vector<double> flat = {7, 7, 7};
  EXPECT_TRUE(std::isnan(Kendall(x3, flat).tau_b));
}

}  // namespace
}  // namespace ra::experiments
