#include "learnability/learnability_config.h"

#include <algorithm>
#include <cmath>
#include <string>

namespace ra::learnability {
namespace {

Status Field(bool ok, const std::string& name, const std::string& rule) {
  if (ok) return {};
  return MakeError(ErrorKind::kInvalidArgument, "invalid_config", "learnability." + name + ": " + rule);
}

}  // namespace

Status LearnabilityConfig::Validate() const {
  RA_TRY(Field(tracks >= 1 && tracks <= kMaxTracks, "tracks", "must be in [1, 100]"));
  RA_TRY(Field(planner_states >= 0 && planner_states <= kMaxStatesPerSource, "planner_states", "must be in [0, 64]"));
  RA_TRY(Field(random_states >= 0 && random_states <= kMaxStatesPerSource, "random_states", "must be in [0, 64]"));
  RA_TRY(Field(planner_states + random_states >= 1, "planner_states", "no states to measure"));
  RA_TRY(Field(prefix_steps >= 1 && prefix_steps <= 1000, "prefix_steps", "must be in [1, 1000]"));
  RA_TRY(Field(rollouts >= 2 && rollouts <= kMaxRollouts, "rollouts", "must be in [2, 64] (the gap needs a spread)"));
  RA_TRY(Field(max_k >= 1 && max_k <= kMaxLookahead, "max_k", "must be in [1, 8]"));
  RA_TRY(Field(threshold > 0 && threshold <= 1, "threshold", "must be in (0, 1]"));
  RA_TRY(Field(optimal_z >= 0 && optimal_z <= 10, "optimal_z", "must be in [0, 10]"));
  RA_TRY(Field(bootstrap_resamples >= 1 && bootstrap_resamples <= 100000, "bootstrap_resamples",
               "must be in [1, 100000]"));
  return {};
}

std::vector<int> LearnabilityConfig::Depths() const {
  std::vector<int> depths;
  for (int k = 1; k <= max_k; k *= 2) depths.push_back(k);
  return depths;
}

nlohmann::json ToJson(const LearnabilityConfig& c) {
  return {{"tracks", c.tracks},
          {"planner_states", c.planner_states},
          {"random_states", c.random_states},
          {"prefix_steps", c.prefix_steps},
          {"rollouts", c.rollouts},
          {"max_k", c.max_k},
          {"threshold", c.threshold},
          {"optimal_z", c.optimal_z},
          {"seed", c.seed},
          {"bootstrap_resamples", c.bootstrap_resamples}};
}

const config::Table<LearnabilityConfig>& LearnabilityConfigFields() {
  using C = LearnabilityConfig;
  using config::In;
  static const config::Table<C> table = {
      config::Integer("tracks", &C::tracks, "", In(1, kMaxTracks), "the ranking's first tracks measured"),
      config::Integer("planner_states", &C::planner_states, "", In(0, kMaxStatesPerSource),
                      "states per track sampled from the planner's episode prefix"),
      config::Integer("random_states", &C::random_states, "", In(0, kMaxStatesPerSource),
                      "states per track sampled from a uniformly random walk"),
      config::Integer("prefix_steps", &C::prefix_steps, "steps", In(1, 1000), "length of both prefixes"),
      config::Integer("rollouts", &C::rollouts, "", In(2, kMaxRollouts), "random rollouts per lookahead leaf"),
      config::Integer("max_k", &C::max_k, "steps", In(1, kMaxLookahead), "deepest lookahead (depths 1, 2, 4, …)"),
      config::Number("threshold", &C::threshold, "", config::InLoOpen(0, 1),
                     "share of states the effective horizon must solve"),
      config::Number("optimal_z", &C::optimal_z, "", In(0, 10),
                     "standard errors within which an action counts as optimal"),
      config::Integer("seed", &C::seed, "", config::NoBounds(), "mixed with each track seed and state index"),
      config::Integer("bootstrap_resamples", &C::bootstrap_resamples, "", In(1, 100000),
                      "track resamples of the effective horizon's interval"),
  };
  return table;
}

Result<LearnabilityConfig> LearnabilityConfigFromJson(const nlohmann::json& j, const LearnabilityConfig& base) {
  if (!j.is_object()) return FieldError("", "must be a JSON object (LearnabilityConfig)");
  RA_ASSIGN_OR_RETURN(LearnabilityConfig c, config::FromJson(LearnabilityConfigFields(), j, "", base));
  RA_TRY(config::ValidateFields(LearnabilityConfigFields(), c, ""));
  RA_TRY(c.Validate());
  return c;
}

double LearnabilitySimSteps(const LearnabilityConfig& c, int iterations, int depth, int ranking_tracks) {
  const double tracks = std::max(1, std::min(c.tracks, ranking_tracks));
  const double search = static_cast<double>(iterations) * (depth + 1);
  // Per track: the planner's prefix (one search a step), the random walk, one judging
  // search per random state (state_sample.cc).
  const double sampling = c.prefix_steps * (search + 1) + c.prefix_steps + c.random_states * search;
  // Per state and depth k: 3 + 9 + … + 3^k expansion steps, and m rollouts of H − k steps
  // from each of the 3^k leaves (lookahead.cc).
  double lookahead = 0;
  for (int k : c.Depths()) {
    const double leaves = std::pow(3.0, k);
    lookahead += 1.5 * (leaves - 1) + leaves * c.rollouts * std::max(0, depth - k);
  }
  return tracks * (sampling + (c.planner_states + c.random_states) * lookahead);
}

}  // namespace ra::learnability
