// The learnability axis in gate and study jobs (docs/learnability.md, docs/service.md):
// the request's "learnability" flag, read as rank jobs read it, and the axis measured on a
// finished ranking through the same function as rank jobs (learnability/rank_axis.h).
#pragma once

#include <atomic>
#include <vector>

#include <nlohmann/json.hpp>

#include "common/error.h"
#include "learnability/rank_axis.h"
#include "mcts/rank.h"

namespace ra::service {

// The request's "learnability": absent is false; a non-boolean is an error naming it.
Result<bool> ReadLearnabilityFlag(const nlohmann::json& request);

// mcts::ToJson(report)'s "ranking" rows with each ranked candidate's "learnability", and
// "predicted_learner_order", "learner_order_rule", "learnability_config", as a rank job's
// result carries them; "sim_steps" the measurement's simulator steps.
// Stops between rewards with kCancelled once `cancel` is set and true.
Result<nlohmann::json> LearnabilityAxis(const mcts::RankReport& report,
                                        const std::vector<learnability::LearnabilityCandidate>& candidates,
                                        const std::atomic<bool>* cancel = nullptr);

}  // namespace ra::service
