// The CI gate (issue 14): is a changed reward (the candidate) acceptable against the one
// it replaces (the baseline)? Both are ranked with mcts::Rank on the same seeded tracks
// (no reference rows, no adaptive stopping: every rule sees every seed), the candidate's
// static audit is read for forbidden warnings, the MPC upper bound is solved only when a
// rule needs it, and the rules (rules.h) are evaluated on those figures (verdict.h).
// Deterministic: the same inputs give the same verdict and figures.
#pragma once

#include <memory>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "common/error.h"
#include "common/run_control.h"
#include "gate/rules.h"
#include "gate/verdict.h"
#include "mcts/rank.h"
#include "reward/compiled_reward.h"

namespace ra::gate {

struct GateSide {
  std::string name;  // shown in reports (file stem, stored name)
  std::shared_ptr<const reward::CompiledReward> reward;
};

struct GateConfig {
  mcts::RankConfig rank{};  // env, mcts, tracks (references and adaptive are forced off)
  Rules rules{};
};

// The rank-config keys a gate accepts ("tracks", "mcts", "env") strictly, plus "rules":
// {"tracks": {...}, "mcts": {...}, "env": {...}, "rules": {...}}; unknown keys are field
// errors. Defaults are the ranking's, except 20 tracks (kDefaultGateTracks).
inline constexpr int kDefaultGateTracks = 20;  // a CI gate runs on every change

Result<GateConfig> GateConfigFromJson(const nlohmann::json& j);
nlohmann::json ToJson(const GateConfig& config);

struct GateReport {
  Verdict verdict;
  std::string candidate;  // names
  std::string baseline;
  Measurements measured;
  nlohmann::json ranking;  // mcts::ToJson of the two-row ranking (rows "candidate", "baseline")
  // That ranking itself (null when the pair was certified equivalent and not ranked): what
  // the learnability axis reads (docs/learnability.md).
  std::shared_ptr<const mcts::RankReport> ranked;
  GateConfig config;
  double wall_s = 0;
  std::int64_t sim_steps = 0;
};

// Fails with kInvalidArgument for a bad config, kCancelled on cancel.
Result<GateReport> RunGate(const GateSide& candidate, const GateSide& baseline, const GateConfig& config,
                           const RunControl& control = {});

// {"verdict", "reasons", "rules", "candidate": {name, stats}, "baseline": {…}, "ranking",
//  "config", "wall_s", "sim_steps"}
nlohmann::json ToJson(const GateReport& report);

}  // namespace ra::gate
