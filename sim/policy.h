// A policy is anything that picks an action for the current environment state
// (the tiny seam every agent goes through: references, MCTS, DQN).
#pragma once

#include "sim/lane_env.h"

namespace ra::sim {

class Policy {
 public:
  virtual ~Policy() = default;
  // Called once at the start of each episode, after env.Reset().
  virtual void BeginEpisode(const LaneEnv& /*env*/) {}
  virtual int Act(const LaneEnv& env) = 0;
};

}  // namespace ra::sim
