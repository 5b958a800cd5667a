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
  // True once the policy gave up on the episode (it was cancelled, or it cannot act:
  // e.g. a planner whose reward is not finite). RunEpisode then ends the episode at once
  // and marks it abandoned; the policy's owner knows why.
  virtual bool Abandoned() const { return false; }
};

}  // namespace ra::sim
