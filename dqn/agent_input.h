// What the Q-network sees.
//
// The paper's observation (Eq. 1) is [|d|, ψ, ψ*1 … ψ*8]; it leaves out the steering angle δ,
// yet every action changes δ by ±0.1 rad and δ then persists, so from one observation a
// memoryless network cannot tell whether the car is turning: the task it faces is partially
// observable (two states with equal observations need opposite actions). MCTS plans on the
// full simulator state and has no such handicap. Two remedies, each a config field:
// `DqnConfig::observe_steering` appends δ (rad) as an 11th number to each frame — the
// steering angle every real vehicle measures — and `DqnConfig::frame_stack` feeds the last
// k frames (frame_stack.h), from which δ can be inferred. The network's input size says
// which input an agent was trained with (ShapeOfInputSize).
#pragma once

#include <array>
#include <optional>
#include <span>

#include "sim/lane_env.h"

namespace ra::dqn {

inline constexpr int kSteeringInputSize = sim::kObsSize + 1;
// Cap of DqnConfig::frame_stack. Below 11 it also keeps k·10 and j·11 distinct for all
// k, j ≤ the cap, so an input size names its shape unambiguously.
inline constexpr int kMaxFrameStack = 8;
static_assert(kMaxFrameStack < kSteeringInputSize);
inline constexpr int kMaxAgentInputSize = kMaxFrameStack * kSteeringInputSize;

// Floats of one frame: the 10 observations, then δ when observed.
inline constexpr int AgentInputSize(bool observe_steering) {
  return observe_steering ? kSteeringInputSize : sim::kObsSize;
}

// The network's input: frame_stack frames of AgentInputSize(observe_steering) floats.
struct AgentInputShape {
  int frame_stack = 1;
  bool observe_steering = false;

  constexpr int FrameSize() const { return AgentInputSize(observe_steering); }
  constexpr int Size() const { return frame_stack * FrameSize(); }
  constexpr bool Valid() const { return frame_stack >= 1 && frame_stack <= kMaxFrameStack; }
  friend constexpr bool operator==(const AgentInputShape&, const AgentInputShape&) = default;
};

// The shape whose Size() is `input_size`, or nothing if no valid shape has it.
inline constexpr std::optional<AgentInputShape> ShapeOfInputSize(int input_size) {
  for (bool steer : {false, true}) {
    const int frame = AgentInputSize(steer);
    if (input_size % frame == 0 && input_size / frame >= 1 && input_size / frame <= kMaxFrameStack) {
      return AgentInputShape{input_size / frame, steer};
    }
  }
  return std::nullopt;
}

// One frame; room for either size, the first AgentInputSize() entries are used.
using AgentInput = std::array<float, kSteeringInputSize>;

inline std::span<const float> FillAgentInput(const sim::Observation& obs, double delta,
                                             bool observe_steering, AgentInput& out) {
  for (std::size_t i = 0; i < obs.size(); ++i) out[i] = static_cast<float>(obs[i]);
  out[sim::kObsSize] = observe_steering ? static_cast<float>(delta) : 0.0f;
  return {out.data(), static_cast<std::size_t>(AgentInputSize(observe_steering))};
}

}  // namespace ra::dqn
