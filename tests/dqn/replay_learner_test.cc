#include <algorithm>
#include <array>
#include <span>
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "dqn/learner.h"
#include "dqn/replay_buffer.h"

namespace ra::dqn {
namespace {

std::array<float, 2> Obs(float v) { return {v, -v}; }

TEST(ReplayBuffer, RingOverwritesTheOldest) {
  ReplayBuffer replay(3, 2);
  for (int i = 0; i < 5; ++i) {
    EXPECT_EQ(replay.next_slot(), i % 3);
    replay.Add(Obs(static_cast<float>(i)), i % 3, 10.0f * static_cast<float>(i),
               Obs(static_cast<float>(i) + 0.5f), i == 4);
    EXPECT_EQ(replay.size(), std::min(i + 1, 3));
  }
  // Slots hold transitions 3, 4, 2.
  const int expected[3] = {3, 4, 2};
  for (int slot = 0; slot < 3; ++slot) {
    const int t = expected[slot];
    EXPECT_EQ(replay.obs(slot)[0], static_cast<float>(t));
    EXPECT_EQ(replay.obs(slot)[1], -static_cast<float>(t));
    EXPECT_EQ(replay.next_obs(slot)[0], static_cast<float>(t) + 0.5f);
    EXPECT_EQ(replay.reward(slot), 10.0f * static_cast<float>(t));
    EXPECT_EQ(replay.action(slot), t % 3);
    EXPECT_EQ(replay.terminal(slot), t == 4);
  }
}

TEST(ReplayBuffer, SamplesUniformlyOverFilledSlots) {
  constexpr int kCapacity = 10;
  ReplayBuffer replay(kCapacity, 2);
  for (int i = 0; i < 7; ++i) replay.Add(Obs(static_cast<float>(i)), 0, static_cast<float>(i), Obs(0), false);
  ReplayBatch batch;
  batch.Resize(2, 64);
  Rng rng(5);
  std::vector<int> counts(kCapacity, 0);
  constexpr int kRounds = 2000;
  for (int r = 0; r < kRounds; ++r) {
    replay.Sample(rng, batch);
    for (int j = 0; j < batch.size(); ++j) {
      const int slot = batch.indices[static_cast<std::size_t>(j)];
      ASSERT_GE(slot, 0);
      ASSERT_LT(slot, 7);  // never an unfilled slot
      // The batch columns are the stored transition of that slot.
      ASSERT_EQ(batch.obs(0, j), static_cast<float>(slot));
      ASSERT_EQ(batch.rewards[static_cast<std::size_t>(j)], static_cast<float>(slot));
      ++counts[static_cast<std::size_t>(slot)];
    }
  }
  // Chi-square over 7 cells, 6 degrees of freedom: 22.5 is the 0.999 quantile.
  const double expected = kRounds * 64 / 7.0;
  double chi2 = 0;
  for (int s = 0; s < 7; ++s) chi2 += std::pow(counts[static_cast<std::size_t>(s)] - expected, 2) / expected;
  EXPECT_LT(chi2, 22.5);
}

// The update's loss equals the Huber loss of the DQN / double-DQN target computed by hand
// with one-sample forward passes; terminal transitions drop the bootstrap term.
void CheckTargets(bool double_dqn) {
  DqnConfig config;
  config.hidden = {8, 8};
  config.batch_size = 4;
  config.double_dqn = double_dqn;
  config.gamma = 0.9;
  Rng init(1);
  Learner learner(config, init);
  // Make target and online differ, so the double-DQN argmax matters.
  {
    Rng r(2);
    learner.mutable_online().InitUniform(r);
  }
  ReplayBatch batch;
  batch.Resize(10, 4);
  Rng rng(3);
  for (int j = 0; j < 4; ++j) {
    for (int i = 0; i < 10; ++i) {
      batch.obs(i, j) = static_cast<float>(rng.Uniform(-1, 1));
      batch.next_obs(i, j) = static_cast<float>(rng.Uniform(-1, 1));
    }
    batch.actions[static_cast<std::size_t>(j)] = j % 3;
    batch.rewards[static_cast<std::size_t>(j)] = static_cast<float>(j) - 1.5f;
    batch.not_terminal[static_cast<std::size_t>(j)] = j == 2 ? 0.0f : 1.0f;
  }
  ActWorkspace ws;
  double expected_loss = 0;
  for (int j = 0; j < 4; ++j) {
    std::vector<float> s(batch.obs.col(j), batch.obs.col(j) + 10);
    std::vector<float> s2(batch.next_obs.col(j), batch.next_obs.col(j) + 10);
    auto copy = [](std::span<const float> v) { return std::vector<float>(v.begin(), v.end()); };
    const std::vector<float> q = copy(ForwardOne(learner.online(), s, ws));
    const std::vector<float> q_target = copy(ForwardOne(learner.target(), s2, ws));
    const std::vector<float> q_online_next = copy(ForwardOne(learner.online(), s2, ws));
    float next = double_dqn ? q_target[static_cast<std::size_t>(ArgMax(q_online_next.data(), 3))]
                            : *std::max_element(q_target.begin(), q_target.end());
    if (j == 2) next = 0;  // terminal: no bootstrap
    const float y = batch.rewards[static_cast<std::size_t>(j)] + 0.9f * next;
    expected_loss += Huber(q[static_cast<std::size_t>(j % 3)] - y, 1.0f);
  }
  expected_loss /= 4;
  const UpdateStats stats = learner.Update(batch);
  EXPECT_NEAR(stats.loss, expected_loss, 1e-5 * std::max(1.0, expected_loss));
  EXPECT_EQ(learner.updates(), 1);
}

TEST(Learner, DqnTargetsAndTerminalHandling) { CheckTargets(false); }
TEST(Learner, DoubleDqnTargets) { CheckTargets(true); }

TEST(Learner, RepeatedUpdatesOnOneBatchReduceTheLoss) {
  DqnConfig config;
  config.batch_size = 16;
  config.lr = 1e-3;
  Rng init(4);
  Learner learner(config, init);
  ReplayBatch batch;
  batch.Resize(10, 16);
  Rng rng(9);
  for (int j = 0; j < 16; ++j) {
    for (int i = 0; i < 10; ++i) {
      batch.obs(i, j) = static_cast<float>(rng.Uniform(-1, 1));
      batch.next_obs(i, j) = batch.obs(i, j);
    }
    batch.actions[static_cast<std::size_t>(j)] = j % 3;
    batch.rewards[static_cast<std::size_t>(j)] = 1.0f;
    batch.not_terminal[static_cast<std::size_t>(j)] = 0.0f;  // targets are exactly the rewards
  }
  const float first = learner.Update(batch).loss;
  float last = first;
  for (int k = 0; k < 300; ++k) last = learner.Update(batch).loss;
  EXPECT_LT(last, 0.01f * first);
}

}  // namespace
}  // namespace ra::dqn
