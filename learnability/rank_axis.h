// The learnability axis beside a ranking's (docs/learnability.md), shared by `rank
// --learnability` and a rank job's "learnability": true. After mcts::Rank, each ranked
// candidate is measured on the ranking's first tracks with the ranking's MCTS config; its
// row in the report's JSON gains "learnability" and the report "predicted_learner_order"
// (learner_order.h), "learner_order_rule" and "learnability_config".
#pragma once

#include <atomic>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "common/error.h"
#include "learnability/learnability.h"
#include "mcts/rank.h"

namespace ra::learnability {

struct LearnabilityCandidate {
  std::string name;
  std::shared_ptr<const reward::RewardFn> reward;
};

// `report_json` is mcts::ToJson(report) (with or without detail: only the order of its
// "ranking" rows matters). Rows are matched to candidates by name; unranked (failed)
// candidates are skipped. The measurement runs on report.config.threads threads. Once
// `cancel` is set and true it stops before the next candidate with kCancelled.
Status AttachLearnability(nlohmann::json& report_json, const mcts::RankReport& report,
                          const std::vector<LearnabilityCandidate>& candidates, LearnabilityConfig config,
                          const std::atomic<bool>* cancel = nullptr);

}  // namespace ra::learnability
