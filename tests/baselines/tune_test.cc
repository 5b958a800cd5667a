// Tuning on a spec whose best parameter is known by construction: the in-lane reward
// 1 − |d| − (a − 0.3)² with a heavy leaving penalty. The planner's choices do not depend
// on the constant (a − 0.3)² (the penalty dominates every rollout that leaves), so mean
// steps are equal for all a and the tie-break by mean return peaks at a = 0.3.
#include <cmath>
#include <cstdlib>

#include <gtest/gtest.h>

#include "baselines/tune.h"
#include "reward/compiled_reward.h"

namespace ra::baselines {
namespace {

constexpr const char* kSpec =
    "# best a = 0.3 by construction\n"
    "param a = -0.6 in [-1, 1];\n"
    "off_track ? -1000 : 1 - abs(d) - (a - 0.3)^2\n";

TuneConfig SmallConfig(solvers::BoxAlgorithm algorithm) {
  TuneConfig c;
  c.algorithm = algorithm;
  c.budget = 14;
  c.rank.tracks = 2;
  c.rank.env.max_steps = std::getenv("RA_SANITIZED") ? 40 : 80;
  c.rank.mcts.iterations = 20;
  return c;
}

TEST(TuneTest, FindsKnownBestParameter) {
  for (auto algorithm : {solvers::BoxAlgorithm::kBobyqa, solvers::BoxAlgorithm::kDirectL}) {
    auto r = Tune(kSpec, SmallConfig(algorithm));
    ASSERT_TRUE(r.has_value()) << r.error().message;
    ASSERT_EQ(r->names.size(), 1u);
    EXPECT_NEAR(r->best.x[0], 0.3, 0.05) << solvers::BoxAlgorithmName(algorithm);
    EXPECT_GE(r->best.mean_steps, r->start.mean_steps);
    EXPECT_LE(static_cast<int>(r->trace.size()), 14);
    auto tuned = reward::Compile(r->rewritten_source);
    ASSERT_TRUE(tuned.has_value());
    EXPECT_NEAR(tuned->Params()[0].value, r->best.x[0], 1e-5);
  }
}

TEST(TuneTest, SameInputsSameResult) {
  auto a = Tune(kSpec, SmallConfig(solvers::BoxAlgorithm::kBobyqa));
  auto b = Tune(kSpec, SmallConfig(solvers::BoxAlgorithm::kBobyqa));
  ASSERT_TRUE(a && b);
  ASSERT_EQ(a->trace.size(), b->trace.size());
  for (std::size_t i = 0; i < a->trace.size(); ++i) EXPECT_EQ(a->trace[i].x, b->trace[i].x);
  EXPECT_EQ(a->best.x, b->best.x);
}

TEST(TuneTest, RewriteReplacesOnlyTheValue) {
  auto r = RewriteParams("param k = 1.5e0 in [0, 3]; # k = 9\nk * d", {{"k", 2.25}});
  ASSERT_TRUE(r.has_value());
  EXPECT_EQ(*r, "param k = 2.25 in [0, 3]; # k = 9\nk * d");
}

TEST(TuneTest, SpecWithoutRangedParamsIsAnError) {
  auto r = Tune("param k = 1; k * d", SmallConfig(solvers::BoxAlgorithm::kBobyqa));
  ASSERT_FALSE(r.has_value());
  EXPECT_EQ(r.error().code, "nothing_to_tune");
}

}  // namespace
}  // namespace ra::baselines
