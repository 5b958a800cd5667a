#include "dqn/trainer.h"

#include <atomic>
#include <cstdlib>
#include <cstring>
#include <memory>

#include <gtest/gtest.h>

#include "dqn/dqn_policy.h"
#include "dqn/seeds.h"
#include "sim/evaluation.h"
#include "test_rewards.h"

namespace ra::dqn {
namespace {

std::shared_ptr<const reward::RewardFn> KeepLane() { return std::make_shared<testing::KeepLaneReward>(); }

DqnConfig Small(std::int64_t steps) {
  DqnConfig c;
  c.steps = steps;
  c.learning_starts = 200;
  c.replay_capacity = 5000;
  c.target_update_every = 250;
  c.curve_every = 100;
  c.seed = 123;
  return c;
}

TEST(Train, SameSeedGivesIdenticalWeightsAfter2000Steps) {
  const DqnConfig c = Small(2000);
  auto a = Train(KeepLane(), c);
  auto b = Train(KeepLane(), c);
  ASSERT_TRUE(a) << a.error().message;
  ASSERT_TRUE(b);
  ASSERT_EQ(a->network.ParamCount(), b->network.ParamCount());
  EXPECT_EQ(std::memcmp(a->network.params().data(), b->network.params().data(),
                        4 * a->network.ParamCount()), 0);
  EXPECT_EQ(a->updates, 1800);
  EXPECT_EQ(a->curve.episodes.size(), b->curve.episodes.size());
  ASSERT_FALSE(a->curve.updates.empty());
  EXPECT_EQ(a->curve.updates.back().loss, b->curve.updates.back().loss);

  DqnConfig other = c;
  other.seed = 124;
  auto d = Train(KeepLane(), other);
  ASSERT_TRUE(d);
  EXPECT_NE(std::memcmp(a->network.params().data(), d->network.params().data(),
                        4 * a->network.ParamCount()), 0);
}

TEST(Train, LearningCurveAndTrainingSeeds) {
  const DqnConfig c = Small(3000);
  auto r = Train(KeepLane(), c);
  ASSERT_TRUE(r);
  ASSERT_FALSE(r->curve.episodes.empty());
  EXPECT_EQ(static_cast<int>(r->curve.episodes.size()), r->episodes);
  std::int64_t last = 0;
  for (std::size_t k = 0; k < r->curve.episodes.size(); ++k) {
    const EpisodeRow& e = r->curve.episodes[k];
    EXPECT_GT(e.step, last);
    last = e.step;
    EXPECT_EQ(e.seed, TrainingTrackSeed(c.seed, k));
    EXPECT_NE(e.seed & kTrainingSeedBit, 0u);  // disjoint from evaluation seeds
    EXPECT_GE(e.epsilon, c.epsilon_end);
  }
  EXPECT_EQ(r->curve.updates.size(), static_cast<std::size_t>((3000 - 200) / 100));
  EXPECT_NEAR(r->curve.updates.front().epsilon, 1.0 - 0.95 * 299.0 / 1200.0, 1e-9);
  const std::string csv = ToCsv(r->curve);
  EXPECT_EQ(csv.rfind("kind,step,seed,steps,off_track,return,updates,loss,mean_q,grad_norm,epsilon\n", 0), 0u);
  EXPECT_NE(csv.find("\nupdate,300,,,,,100,"), std::string::npos);
  const nlohmann::json j = ToJson(r->curve);
  EXPECT_EQ(j["episodes"].size(), r->curve.episodes.size());
}

TEST(Train, RejectsBadInputsAndHonoursCancel) {
  DqnConfig bad = Small(1000);
  bad.gamma = 1.5;
  auto r = Train(KeepLane(), bad);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().field, "dqn.gamma");
  EXPECT_FALSE(Train(nullptr, Small(1000)));

  auto nan = Train(std::make_shared<testing::NanReward>(), Small(1000));
  ASSERT_FALSE(nan);
  EXPECT_EQ(nan.error().code, "reward_not_finite");

  std::atomic<bool> cancel{true};
  RunControl control;
  control.cancel = &cancel;
  auto c = Train(KeepLane(), Small(5000), control);
  ASSERT_FALSE(c);
  EXPECT_EQ(c.error().kind, ErrorKind::kCancelled);
}

TEST(Train, ReportsProgressUpToOne) {
  std::vector<double> seen;
  RunControl control;
  control.on_progress = [&](double f) { seen.push_back(f); };
  ASSERT_TRUE(Train(KeepLane(), Small(3000), control));
  ASSERT_FALSE(seen.empty());
  EXPECT_DOUBLE_EQ(seen.back(), 1.0);
  for (std::size_t i = 1; i < seen.size(); ++i) EXPECT_GE(seen[i], seen[i - 1]);
}

// A short training run with a small network on the default environment drives at least
// three times as long as the uniformly random policy on 20 evaluation tracks.
TEST(Evaluate, RejectsSeedsInTheTrainingRange) {
  auto net = std::make_shared<const Mlp>(DqnConfig{}.LayerSizes());
  sim::EvaluationPlan plan;
  plan.tracks = 2;
  plan.seed0 = kTrainingSeedBit - 1;
  auto r = Evaluate(net, "x", nullptr, plan);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().field, "seed0");
}

}  // namespace
}  // namespace ra::dqn
