// A short DQN training run against the random reference policy (here, not in tests/dqn:
// the DQN's tests do not reach up to baselines/).
#include <cstdio>
#include <cstdlib>
#include <memory>

#include <gtest/gtest.h>

#include "baselines/reference_policies.h"
#include "dqn/dqn_policy.h"
#include "dqn/trainer.h"
#include "sim/evaluation.h"
#include "tests/dqn/test_rewards.h"

namespace ra::dqn {
namespace {

std::shared_ptr<const reward::RewardFn> KeepLane() { return std::make_shared<testing::KeepLaneReward>(); }

TEST(Train, ShortTrainingBeatsRandomThreefold) {
  DqnConfig c;
  c.hidden = {32, 32};
  c.steps = std::getenv("RA_SANITIZED") ? 15000 : 30000;
  c.learning_starts = 1000;
  c.target_update_every = 500;
  c.lr = 1e-3;
  c.seed = 1;
  auto trained = Train(KeepLane(), c);
  ASSERT_TRUE(trained) << trained.error().message;
  sim::EvaluationPlan plan;
  plan.tracks = 20;
  plan.seed0 = 0;
  plan.threads = 1;
  auto net = std::make_shared<const Mlp>(trained->network);
  auto dqn = Evaluate(net, "dqn", KeepLane(), plan);
  ASSERT_TRUE(dqn) << dqn.error().message;
  auto random = sim::RunEpisodes([] { return std::make_unique<baselines::RandomPolicy>(7); },
                                 KeepLane(), plan);
  ASSERT_TRUE(random);
  const sim::PolicyStats rs = sim::Summarize("random", *random, 0);
  std::printf("random %.1f steps, dqn %.1f steps (%.0f training steps/s)\n", rs.mean_steps,
              dqn->mean_steps, trained->steps_per_s);
  EXPECT_GE(dqn->mean_steps, 3.0 * rs.mean_steps);
  EXPECT_EQ(dqn->episodes, 20);
  EXPECT_EQ(dqn->seeds.front(), 0u);
}

}  // namespace
}  // namespace ra::dqn
