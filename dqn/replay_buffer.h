// Uniform experience replay (Mnih et al. 2015): a fixed-capacity ring of transitions
// (s, a, r, s', terminal); once full, each new transition overwrites the oldest. Batches
// are drawn uniformly with replacement, as in DQN and Stable-Baselines3.
//
// `terminal` marks only true terminations (leaving the lane): the target then has no
// bootstrap term. A truncated episode (max_steps, end of track) stores terminal = false
// and its real last observation as s', so the target bootstraps from it.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "common/rng.h"
#include "dqn/float_matrix.h"

namespace ra::dqn {

// One sampled batch, column j = transition j; preallocated and refilled in place.
struct ReplayBatch {
  FloatMatrix obs;                  // obs_size × B
  FloatMatrix next_obs;             // obs_size × B
  std::vector<int> actions;         // B
  FloatVec rewards;       // B
  FloatVec not_terminal;  // B: 0 where the transition ended the episode off track
  std::vector<std::int32_t> indices;  // B: ring slots the batch came from

  void Resize(int obs_size, int batch);
  int size() const { return static_cast<int>(actions.size()); }
};

class ReplayBuffer {
 public:
  ReplayBuffer(int capacity, int obs_size);

  void Add(std::span<const float> obs, int action, float reward, std::span<const float> next_obs,
           bool terminal);

  int size() const { return size_; }
  int capacity() const { return capacity_; }
  // Slot the next Add() writes.
  int next_slot() const { return next_; }

  // Fills `batch` (already sized) with uniform draws; requires size() > 0.
  void Sample(Rng& rng, ReplayBatch& batch) const;

  // Stored transition of slot i (for tests).
  int action(int i) const { return actions_[static_cast<std::size_t>(i)]; }
  float reward(int i) const { return rewards_[static_cast<std::size_t>(i)]; }
  bool terminal(int i) const { return not_terminal_[static_cast<std::size_t>(i)] == 0.0f; }
  std::span<const float> obs(int i) const { return {obs_.col(i), static_cast<std::size_t>(obs_size_)}; }
  std::span<const float> next_obs(int i) const {
    return {next_obs_.col(i), static_cast<std::size_t>(obs_size_)};
  }

 private:
  int capacity_;
  int obs_size_;
  int size_ = 0;
  int next_ = 0;
  FloatMatrix obs_;       // obs_size × capacity
  FloatMatrix next_obs_;  // obs_size × capacity
  std::vector<int> actions_;
  FloatVec rewards_;
  FloatVec not_terminal_;
};

}  // namespace ra::dqn
