// Re-driving a finished rank job's candidates on one evaluation seed, for plots the
// stored result does not hold (the trajectories of another seed, the tree at another
// step). Deterministic: MctsPolicy seeds its rollouts from (config seed, track seed), so
// a replay is the very episode the ranking ran.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "common/error.h"
#include "plots/trajectories_svg.h"

namespace ra::service {

// Simulator steps a replay may cost at most (≈ 4–8 s on one core); beyond it the plot
// route answers 422 "plot_too_expensive" instead of tying up an HTTP thread.
inline constexpr std::int64_t kMaxReplaySimSteps = 40'000'000;

// Upper bound of a replay's simulator steps: candidates × steps × iterations × (depth + 1).
std::int64_t ReplayCost(const nlohmann::json& config, int candidates, int steps);

// Every candidate of the job's normalised config driven on `seed`, with traces.
Result<std::vector<plots::CandidatePath>> ReplayTrajectories(const nlohmann::json& config, std::uint64_t seed);

// The search tree of `candidate` at decision `step` on `seed` ({"step", "chosen_action",
// "nodes"}); kInvalidArgument naming "step" when the episode ends before it.
Result<nlohmann::json> ReplayTree(const nlohmann::json& config, std::uint64_t seed, const std::string& candidate,
                                  int step);

}  // namespace ra::service
