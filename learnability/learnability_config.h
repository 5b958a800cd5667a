// Configuration of the learnability measurement (docs/learnability.md): how many states
// are sampled on which tracks, and the lookahead depths and rollouts that judge them.
#pragma once

#include <cstdint>
#include <vector>

#include <nlohmann/json.hpp>

#include "common/config_fields.h"
#include "common/error.h"

namespace ra::learnability {

inline constexpr int kMaxLookahead = 8;   // 3^8 leaves per state is the affordable ceiling
inline constexpr int kMaxTracks = 100;
inline constexpr int kMaxStatesPerSource = 64;
inline constexpr int kMaxRollouts = 64;

struct LearnabilityConfig {
  int tracks = 10;             // the ranking's first tracks measured (fewer if it has fewer)
  int planner_states = 8;      // states per track sampled from the planner's episode prefix
  int random_states = 8;       // states per track sampled from a uniformly random walk
  int prefix_steps = 64;       // both prefixes are this many steps long (at most), steps
  int rollouts = 8;            // m: random rollouts per lookahead leaf
  int max_k = 4;               // deepest lookahead; depths are 1, 2, 4, … up to it
  double threshold = 0.95;     // the effective horizon is the smallest k solving this share
  // An action is optimal when its mean backed-up value in the full-budget search is
  // within this many standard errors of the played action's (docs/learnability.md).
  double optimal_z = 1.96;
  std::uint64_t seed = 0;      // mixed with each track seed and state index
  int bootstrap_resamples = 1000;  // resamples of tracks for the effective horizon's CI
  int threads = 0;             // 0 = all cores; numbers are the same for any count

  Status Validate() const;
  // 1, 2, 4, … ≤ max_k.
  std::vector<int> Depths() const;
};

nlohmann::json ToJson(const LearnabilityConfig& config);

// The config as a job field (a predictive-validity study's "learnability",
// docs/learnability.md): every field but `threads` (the worker's). Absent keys keep
// `base`; unknown keys, bad values and Validate's failures are errors naming the field.
const config::Table<LearnabilityConfig>& LearnabilityConfigFields();
Result<LearnabilityConfig> LearnabilityConfigFromJson(const nlohmann::json& j, const LearnabilityConfig& base = {});

// Simulator steps Measure spends at most on one reward (`ranking_tracks` as Measure's;
// every search at its full budget, every rollout to its horizon): what a job's work caps
// count for the measurement.
double LearnabilitySimSteps(const LearnabilityConfig& config, int mcts_iterations, int mcts_depth,
                            int ranking_tracks);

}  // namespace ra::learnability
