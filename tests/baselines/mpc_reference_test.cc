// Upper-bound semantics: the reference return per track and candidate, the fraction and
// bound violations against a policy's per-episode returns.
#include <cmath>
#include <memory>

#include <gtest/gtest.h>

#include "baselines/mpc_reference.h"
#include "baselines/reference_policies.h"
#include "reward/compiled_reward.h"
#include "sim/evaluation.h"

namespace ra::baselines {
namespace {

TEST(MpcReferenceTest, PurePursuitStaysBelowTheReference) {
  sim::EnvConfig env;
  env.max_steps = 200;
  auto r3 = reward::Compile("off_track ? -10 : (vx * cos(psi) - abs(d)) * 0.1", {},
                            {.smooth_epsilon = MpcConfig{}.smooth_epsilon});
  ASSERT_TRUE(r3.has_value());
  auto reward = std::make_shared<const reward::CompiledReward>(std::move(*r3));
  auto ref = SolveReference(env, 0, 2, {{"r3", reward}}, {});
  ASSERT_TRUE(ref.has_value()) << ref.error().message;
  ASSERT_EQ(ref->tracks.size(), 2u);
  for (const ReferenceTrack& t : ref->tracks) {
    EXPECT_FALSE(std::isnan(t.returns[0]));
    EXPECT_EQ(t.steps_in_lane, 200);
  }
  sim::EvaluationPlan plan{env, 0, 2, 1};
  auto episodes = sim::RunEpisodes([] { return std::make_unique<PurePursuitPolicy>(); }, reward, plan);
  ASSERT_TRUE(episodes.has_value());
  const sim::PolicyStats stats = sim::Summarize("pure-pursuit", *episodes, 0);
  const BoundComparison cmp = CompareToReference(*ref, 0, stats);
  EXPECT_EQ(cmp.tracks_compared, 2);
  EXPECT_EQ(cmp.bound_violations, 0);
  ASSERT_TRUE(cmp.fraction.has_value());
  EXPECT_GT(*cmp.fraction, 0.5);
  EXPECT_LE(*cmp.fraction, 1.0);
  // A fabricated policy row that beats the reference on one track is flagged.
  sim::PolicyStats fake = stats;
  fake.returns[1] = ref->tracks[1].returns[0] + 1.0;
  const BoundComparison flagged = CompareToReference(*ref, 0, fake);
  EXPECT_EQ(flagged.bound_violations, 1);
  ASSERT_EQ(flagged.violating_seeds.size(), 1u);
  EXPECT_EQ(flagged.violating_seeds[0], 1u);
  EXPECT_TRUE(ToJson(flagged).contains("bound_violations"));
}

}  // namespace
}  // namespace ra::baselines
