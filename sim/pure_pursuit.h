// The geometric pure-pursuit steering law on the discrete-increment bicycle: the
// reference controller of every ranking (baselines::PurePursuitPolicy) and one of the
// planner's rollout policies (mcts `rollout: "pure_pursuit"`), so it lives here, below both.
#pragma once

#include "sim/env_config.h"
#include "sim/lane_env.h"

namespace ra::sim {

// Aim at the centerline point `lookahead` metres ahead of the projection: wanted
// steering δ* = atan(2 L sin α / ℓ) with L = l_f + l_r, α the angle to that point and ℓ
// its distance. lookahead <= 0 means "max(6 m, 0.8 s × speed)".
double PurePursuitSteering(const LaneEnv& env, double lookahead = 0.0);

// The action whose clamped steering is nearest `wanted` (hold on ties).
int NearestSteeringAction(double delta, double wanted, const EnvConfig& config);

// The pure-pursuit action in env's current state.
inline int PurePursuitAction(const LaneEnv& env, double lookahead = 0.0) {
  return NearestSteeringAction(env.state().delta, PurePursuitSteering(env, lookahead), env.config());
}

}  // namespace ra::sim
