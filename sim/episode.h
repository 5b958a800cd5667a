// Runs one episode of a policy and summarises it with the metrics every report uses.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "sim/lane_env.h"
#include "sim/policy.h"

namespace ra::sim {

struct TraceRow {
  int t;         // step index after the step (1 = first step)
  double x;      // m
  double y;      // m
  double s;      // arc length of the projection, m
  double d;      // signed lateral offset, m
  double psi;    // relative heading, rad
  double delta;  // steering angle, rad
  int action;    // action index taken
  double reward; // reward of the step
};

struct EpisodeResult {
  std::uint64_t seed = 0;     // track seed
  int steps = 0;              // steps before leaving the lane (max_steps if never left)
  int steps_taken = 0;        // steps simulated, including the one that left the lane
  bool off_track = false;     // the episode ended by leaving the lane
  bool truncated = false;     // the episode ended at max_steps or the track's end
  bool abandoned = false;     // the policy gave up (Policy::Abandoned): the metrics are partial
  double total_reward = 0;    // undiscounted sum of rewards
  double mean_abs_d = 0;      // mean |d| over the states after each step, m
  double mean_abs_psi = 0;    // mean |ψ| over the same states, rad
  std::int64_t sim_steps = 0; // every simulator step spent, planning included
  std::vector<TraceRow> trace;  // per step, when requested
};

struct EpisodeOptions {
  bool record_trace = false;
};

// Resets `env`, then steps `policy` until termination or truncation.
EpisodeResult RunEpisode(LaneEnv& env, Policy& policy, const EpisodeOptions& options = {});

// CSV with header t,x,y,s,d,psi,delta,action,reward.
std::string TraceToCsv(const std::vector<TraceRow>& trace);

}  // namespace ra::sim
