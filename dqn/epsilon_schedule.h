// Linear ε-greedy schedule (Mnih et al. 2015): ε falls linearly from `start` to `end`
// over the first `fraction` of the training steps, then stays at `end`.
#pragma once

#include <algorithm>
#include <cstdint>

namespace ra::dqn {

class LinearSchedule {
 public:
  LinearSchedule(double start, double end, double fraction, std::int64_t total_steps)
      : start_(start), end_(end),
        decay_steps_(std::max(1.0, fraction * static_cast<double>(total_steps))) {}

  double operator()(std::int64_t step) const {
    const double f = std::min(1.0, static_cast<double>(step) / decay_steps_);
    return start_ + f * (end_ - start_);
  }

 private:
  double start_;
  double end_;
  double decay_steps_;
};

}  // namespace ra::dqn
