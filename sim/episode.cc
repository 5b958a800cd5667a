#include "sim/episode.h"

#include <cmath>

#include <fmt/format.h>

namespace ra::sim {

EpisodeResult RunEpisode(LaneEnv& env, Policy& policy, const EpisodeOptions& options) {
  env.Reset();
  policy.BeginEpisode(env);
  EpisodeResult r;
  r.seed = env.track().seed();
  double sum_d = 0, sum_psi = 0;
  while (!env.done()) {
    const int action = policy.Act(env);
    if (policy.Abandoned()) {
      r.abandoned = true;
      break;
    }
    const StepOutcome out = env.Advance(action);
    const EnvState& s = env.state();
    r.total_reward += out.reward;
    sum_d += std::abs(s.d);
    sum_psi += std::abs(s.psi);
    if (options.record_trace) {
      r.trace.push_back({s.t, s.x, s.y, s.s, s.d, s.psi, s.delta, action, out.reward});
    }
  }
  const EnvState& s = env.state();
  r.steps_taken = s.t;
  r.off_track = s.terminated;
  r.truncated = s.truncated;
  r.steps = s.terminated ? s.t - 1 : s.t;
  r.sim_steps += s.t;
  if (s.t > 0) {
    r.mean_abs_d = sum_d / s.t;
    r.mean_abs_psi = sum_psi / s.t;
  }
  return r;
}

std::string TraceToCsv(const std::vector<TraceRow>& trace) {
  std::string out = "t,x,y,s,d,psi,delta,action,reward\n";
  for (const TraceRow& r : trace) {
    out += fmt::format("{},{:.6f},{:.6f},{:.4f},{:.6f},{:.6f},{:.4f},{},{:.6g}\n", r.t, r.x, r.y,
                       r.s, r.d, r.psi, r.delta, r.action, r.reward);
  }
  return out;
}

}  // namespace ra::sim
