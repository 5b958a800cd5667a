#include "baselines/mpc_reference.h"

#include <cmath>
#include <limits>
#include <map>

#include "sim/track.h"

namespace ra::baselines {

Result<MpcReference> SolveReference(const sim::EnvConfig& env, std::uint64_t seed0, int tracks,
                                    const std::vector<ReferenceCandidate>& candidates,
                                    const ReferenceOptions& options,
                                    const RunControl& control) {
  RA_TRY(options.config.Validate());
  if (tracks < 1) return FieldError("tracks", "must be >= 1");
  MpcReference out;
  out.config = options.config;
  out.reward_objective = options.reward_objective;
  std::vector<ScoredReward> scored;
  for (const ReferenceCandidate& c : candidates) {
    out.candidates.push_back(c.name);
    scored.push_back({c.name, c.reward});
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const int solves_per_track = 1 + (options.reward_objective ? static_cast<int>(candidates.size()) : 0);
  for (int i = 0; i < tracks; ++i) {
    const std::uint64_t seed = seed0 + static_cast<std::uint64_t>(i);
    auto track = std::make_shared<const sim::Track>(sim::Track::Generate(seed, env));
    ReferenceTrack row;
    row.seed = seed;
    row.returns.assign(candidates.size(), nan);
    MpcConfig tracking = options.config;
    tracking.objective = MpcObjective::kTracking;
    RA_ASSIGN_OR_RETURN(auto t, SolveMpc({track, env, nullptr, scored}, tracking, control));
    row.tracking_status = t.status;
    row.steps_in_lane = t.steps_in_lane;
    row.solve_s += t.solve_s;
    // A trajectory counts when it is what the solver converged to and stays in the lane.
    const bool tracking_ok = solvers::Converged(t.status) && !t.left_lane;
    for (std::size_t c = 0; c < candidates.size(); ++c) {
      if (tracking_ok) row.returns[c] = t.returns[c].second;
      if (!options.reward_objective) continue;
      if (control.Cancelled()) return MakeError(ErrorKind::kCancelled, "cancelled", "cancelled");
      MpcConfig rc = options.config;
      rc.objective = MpcObjective::kReward;
      RA_ASSIGN_OR_RETURN(auto r, SolveMpc({track, env, candidates[c].reward, scored}, rc, control));
      row.solve_s += r.solve_s;
      row.statuses.emplace_back(solvers::SolveStatusName(r.status));
      if (solvers::Converged(r.status) && !r.left_lane) {
        const double v = r.returns[c].second;
        if (std::isnan(row.returns[c]) || v > row.returns[c]) row.returns[c] = v;
      }
      control.Progress(static_cast<double>(i * solves_per_track + 2 + static_cast<int>(c)) /
                       (tracks * solves_per_track));
    }
    out.solve_s += row.solve_s;
    out.tracks.push_back(std::move(row));
    control.Progress(static_cast<double>((i + 1) * solves_per_track) / (tracks * solves_per_track));
  }
  return out;
}

BoundComparison CompareToReference(const MpcReference& reference, int candidate,
                                   const sim::PolicyStats& stats) {
  BoundComparison out;
  std::map<std::uint64_t, const ReferenceTrack*> by_seed;
  for (const ReferenceTrack& t : reference.tracks) by_seed[t.seed] = &t;
  double ref_sum = 0, pol_sum = 0, ref_steps = 0, pol_steps = 0;
  for (std::size_t e = 0; e < stats.seeds.size() && e < stats.returns.size(); ++e) {
    auto it = by_seed.find(stats.seeds[e]);
    if (it == by_seed.end()) continue;
    const double ref = it->second->returns[static_cast<std::size_t>(candidate)];
    if (std::isnan(ref)) continue;
    const double mine = stats.returns[e];
    ref_sum += ref;
    pol_sum += mine;
    ref_steps += it->second->steps_in_lane;
    pol_steps += e < stats.steps.size() ? stats.steps[e] : 0.0;
    out.tracks_compared += 1;
    if (mine > ref + 1e-9 * (1.0 + std::abs(ref))) {
      out.bound_violations += 1;
      out.violating_seeds.push_back(stats.seeds[e]);
    }
  }
  if (out.tracks_compared > 0) {
    const double ref_mean = ref_sum / out.tracks_compared;
    out.reference_mean_return = ref_mean;
    if (ref_mean > 0) out.fraction = (pol_sum / out.tracks_compared) / ref_mean;
    if (ref_steps > 0) out.steps_fraction = pol_steps / ref_steps;
  }
  return out;
}

nlohmann::json ToJson(const BoundComparison& c) {
  return {{"reference_mean_return", c.reference_mean_return ? nlohmann::json(*c.reference_mean_return) : nlohmann::json()},
          {"fraction", c.fraction ? nlohmann::json(*c.fraction) : nlohmann::json()},
          {"steps_fraction", c.steps_fraction},
          {"bound_violations", c.bound_violations},
          {"violating_seeds", c.violating_seeds},
          {"tracks_compared", c.tracks_compared}};
}

nlohmann::json ToJson(const MpcReference& r) {
  nlohmann::json tracks = nlohmann::json::array();
  for (const ReferenceTrack& t : r.tracks) {
    nlohmann::json returns = nlohmann::json::object();
    for (std::size_t c = 0; c < r.candidates.size(); ++c) {
      returns[r.candidates[c]] = std::isnan(t.returns[c]) ? nlohmann::json() : nlohmann::json(t.returns[c]);
    }
    tracks.push_back({{"seed", t.seed},
                      {"tracking_status", solvers::SolveStatusName(t.tracking_status)},
                      {"reward_statuses", t.statuses},
                      {"steps_in_lane", t.steps_in_lane},
                      {"returns", returns},
                      {"solve_s", t.solve_s}});
  }
  return {{"config", ToJson(r.config)},
          {"reward_objective", r.reward_objective},
          {"candidates", r.candidates},
          {"tracks", tracks},
          {"solve_s", r.solve_s}};
}

}  // namespace ra::baselines
