// MCTS as a sim::Policy: one planner per episode, rollout RNG seeded from
// (config seed, track seed) so every episode is reproducible on its own.
#pragma once

#include <optional>

#include <nlohmann/json.hpp>

#include "mcts/uct_planner.h"
#include "sim/policy.h"

namespace ra::mcts {

class MctsPolicy : public sim::Policy {
 public:
  // `capture_at` >= 0 saves the search tree of the decision at that step index.
  explicit MctsPolicy(const MctsConfig& config, int capture_at = -1)
      : config_(config), planner_(config), capture_at_(capture_at) {}

  void BeginEpisode(const sim::LaneEnv& env) override;
  int Act(const sim::LaneEnv& env) override;

  std::int64_t planning_steps() const { return planner_.sim_steps(); }
  // The captured tree ({"step", "nodes":[...]}), if the episode reached `capture_at`.
  const std::optional<nlohmann::json>& captured_tree() const { return captured_; }

 private:
  MctsConfig config_;
  UctPlanner planner_;
  int capture_at_;
  std::optional<nlohmann::json> captured_;
};

}  // namespace ra::mcts
