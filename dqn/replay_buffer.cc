#include "dqn/replay_buffer.h"

#include <algorithm>

#include "common/check.h"

namespace ra::dqn {

void ReplayBatch::Resize(int obs_size, int batch) {
  obs.Resize(obs_size, batch);
  next_obs.Resize(obs_size, batch);
  actions.assign(static_cast<std::size_t>(batch), 0);
  rewards.assign(static_cast<std::size_t>(batch), 0.0f);
  not_terminal.assign(static_cast<std::size_t>(batch), 0.0f);
  indices.assign(static_cast<std::size_t>(batch), 0);
}

ReplayBuffer::ReplayBuffer(int capacity, int obs_size)
    : capacity_(capacity),
      obs_size_(obs_size),
      obs_(obs_size, capacity),
      next_obs_(obs_size, capacity),
      actions_(static_cast<std::size_t>(capacity), 0),
      rewards_(static_cast<std::size_t>(capacity), 0.0f),
      not_terminal_(static_cast<std::size_t>(capacity), 0.0f) {
  RA_CHECK(capacity > 0 && obs_size > 0);
}

void ReplayBuffer::Add(std::span<const float> obs, int action, float reward,
                       std::span<const float> next_obs, bool terminal) {
  RA_CHECK_EQ(static_cast<int>(obs.size()), obs_size_);
  RA_CHECK_EQ(static_cast<int>(next_obs.size()), obs_size_);
  const auto slot = static_cast<std::size_t>(next_);
  std::copy(obs.begin(), obs.end(), obs_.col(next_));
  std::copy(next_obs.begin(), next_obs.end(), next_obs_.col(next_));
  actions_[slot] = action;
  rewards_[slot] = reward;
  not_terminal_[slot] = terminal ? 0.0f : 1.0f;
  next_ = (next_ + 1) % capacity_;
  if (size_ < capacity_) ++size_;
}

void ReplayBuffer::Sample(Rng& rng, ReplayBatch& batch) const {
  RA_CHECK_GT(size_, 0);
  RA_CHECK_EQ(batch.obs.rows(), obs_size_);
  const int n = batch.size();
  const auto width = static_cast<std::size_t>(obs_size_);
  for (int j = 0; j < n; ++j) {
    const auto i = static_cast<int>(rng.Below(static_cast<std::uint32_t>(size_)));
    const auto slot = static_cast<std::size_t>(i);
    const auto col = static_cast<std::size_t>(j);
    batch.indices[col] = i;
    std::copy_n(obs_.col(i), width, batch.obs.col(j));
    std::copy_n(next_obs_.col(i), width, batch.next_obs.col(j));
    batch.actions[col] = actions_[slot];
    batch.rewards[col] = rewards_[slot];
    batch.not_terminal[col] = not_terminal_[slot];
  }
}

}  // namespace ra::dqn
