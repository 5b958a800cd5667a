// The last k agent inputs side by side (`DqnConfig::frame_stack`), the standard remedy for
// an observation that hides part of the state (Mnih et al. 2015 stack 4 Atari frames).
// Here the paper's 10 numbers hide the steering angle δ; two consecutive observations
// show how ψ and the preview headings move, which reveals δ's sign and size.
//
// Layout: frame 0 (oldest) first, frame k−1 (current) last, each AgentInputSize() floats.
// At an episode's start there is no history, so Reset() fills all k slots with the first
// observation: the network sees a car that was standing still in that state, never
// zeros or frames of the previous episode.
#pragma once

#include <algorithm>
#include <array>
#include <span>

#include "common/check.h"
#include "dqn/agent_input.h"

namespace ra::dqn {

class FrameStack {
 public:
  explicit FrameStack(AgentInputShape shape) : shape_(shape) { RA_CHECK(shape.Valid()); }

  // All k slots become `frame` (the first observation of an episode).
  void Reset(std::span<const float> frame) {
    RA_CHECK_EQ(static_cast<int>(frame.size()), shape_.FrameSize());
    for (int f = 0; f < shape_.frame_stack; ++f) std::copy(frame.begin(), frame.end(), Slot(f));
  }

  // Drops the oldest frame and appends `frame` as the current one.
  void Push(std::span<const float> frame) {
    RA_CHECK_EQ(static_cast<int>(frame.size()), shape_.FrameSize());
    const auto width = static_cast<std::size_t>(shape_.FrameSize());
    std::copy(data_.begin() + static_cast<std::ptrdiff_t>(width),
              data_.begin() + static_cast<std::ptrdiff_t>(width) * shape_.frame_stack, data_.begin());
    std::copy(frame.begin(), frame.end(), Slot(shape_.frame_stack - 1));
  }

  // The network's input: Size() floats, oldest frame first.
  std::span<const float> view() const { return {data_.data(), static_cast<std::size_t>(shape_.Size())}; }
  const AgentInputShape& shape() const { return shape_; }

 private:
  float* Slot(int f) { return data_.data() + static_cast<std::ptrdiff_t>(f) * shape_.FrameSize(); }

  AgentInputShape shape_;
  std::array<float, kMaxAgentInputSize> data_{};
};

}  // namespace ra::dqn
