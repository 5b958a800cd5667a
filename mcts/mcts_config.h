// Configuration of the UCT planner (paper Eq. 14); defaults are the SPEC's, except
// `normalize` (docs/mcts.md says why).
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "common/config_fields.h"
#include "common/error.h"

namespace ra::mcts {

enum class BudgetKind {
  kIterations,  // `iterations` search iterations per decision
  kSimSteps,    // iterations until `sim_steps` simulator steps are spent per decision
};

// How many of its K iterations a decision spends (docs/mcts.md, "Per-decision budgets").
enum class DecisionBudget {
  kFixed,     // always K (the paper's setting)
  kAdaptive,  // stop once the played action is clear (stop rule in docs/mcts.md)
};

std::string_view DecisionBudgetName(DecisionBudget budget);

// The policy that plays out a leaf (docs/mcts.md, "Rollout policies").
enum class RolloutPolicy {
  kRandom,       // uniformly random actions (the paper's)
  kHold,         // never steer
  kPurePursuit,  // the geometric pure-pursuit controller (sim/pure_pursuit.h)
  kGreedy,       // the action whose next state has the smallest |d| (3 simulated steps each)
};

std::string_view RolloutName(RolloutPolicy policy);
// Field error on "mcts.rollout" for an unknown name.
Result<RolloutPolicy> RolloutFromName(std::string_view name);

inline constexpr int kMaxIterations = 100000;       // cap on iterations per decision
inline constexpr int kMaxDepth = 1000;              // cap on the planning horizon H
inline constexpr std::int64_t kMaxSimStepsPerDecision = 10000000;

struct MctsConfig {
  int iterations = 200;          // K: search iterations per decision
  double c = 0.7071;             // exploration constant of 2·c·sqrt(2 ln N / n)
  int depth = 30;                // H: planning horizon from the decision (tree + rollout), steps
  double gamma = 0.99;           // discount of rewards along a simulation
  std::uint64_t seed = 0;        // rollout RNG seed (mixed with the track seed per episode)
  // Rescale backed-up returns by the tree's running min/max, so that c means the same for
  // a reward of any scale (on by default: docs/mcts.md; false is the paper's setting).
  bool normalize = true;
  BudgetKind budget = BudgetKind::kIterations;
  std::int64_t sim_steps = 6000; // simulator steps per decision when budget = sim_steps
  bool reuse = false;            // keep the played child's subtree for the next decision
  RolloutPolicy rollout = RolloutPolicy::kRandom;
  // Per-decision budget (iterations budget only): `adaptive` (the default; `fixed` is the
  // paper's setting) ends a decision's search before K once the played action is clear —
  // never before `min_iterations`; then when no rival can overtake it in the iterations
  // left, when it has been the most visited, with twice any rival's visits, for the last
  // `stable_iterations` iterations, or when it has been the same at two checks in a row
  // and, at `stop_confidence`, its mean return exceeds every rival's (separated) or no
  // rival's exceeds it by `indifference` of the tree's value range (the choice no longer
  // matters). The defaults are the setting whose ladders agreed with the fixed budget
  // (docs/mcts.md, "Per-decision budgets").
  DecisionBudget decision_budget = DecisionBudget::kAdaptive;
  int min_iterations = 20;        // no adaptive stop before this many iterations
  double stop_confidence = 0.95;  // confidence of the separation and indifference tests
  int stable_iterations = 20;     // a choice unchanged this long is stable
  double indifference = 0.05;     // share of the tree's value range a rival may lead by (0: off)

  Status Validate() const;
};

// The field table (mcts/mcts_config.cc): JSON, per-field checks, docs/config.md, OpenAPI.
const config::Table<MctsConfig>& MctsConfigFields();

nlohmann::json ToJson(const MctsConfig& config);
Result<MctsConfig> MctsConfigFromJson(const nlohmann::json& j, const MctsConfig& base = {});

}  // namespace ra::mcts
