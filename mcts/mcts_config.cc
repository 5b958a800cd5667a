#include "mcts/mcts_config.h"

#include <array>
#include <cmath>
#include <utility>

#include "common/json_reader.h"

namespace ra::mcts {

namespace {

constexpr std::array<std::pair<RolloutPolicy, std::string_view>, 4> kRollouts = {{
    {RolloutPolicy::kRandom, "random"},
    {RolloutPolicy::kHold, "hold"},
    {RolloutPolicy::kPurePursuit, "pure_pursuit"},
    {RolloutPolicy::kGreedy, "greedy"},
}};

}  // namespace

std::string_view RolloutName(RolloutPolicy policy) {
  for (const auto& [p, name] : kRollouts) {
    if (p == policy) return name;
  }
  return "random";
}

Result<RolloutPolicy> RolloutFromName(std::string_view name) {
  for (const auto& [p, n] : kRollouts) {
    if (n == name) return p;
  }
  return FieldError("mcts.rollout", "must be \"random\", \"hold\", \"pure_pursuit\" or \"greedy\", got \"" +
                                        std::string(name) + "\"");
}

Status MctsConfig::Validate() const {
  if (iterations < 1 || iterations > kMaxIterations) {
    return FieldError("mcts.iterations",
                      "must be in [1, " + std::to_string(kMaxIterations) + "], got " +
                          std::to_string(iterations));
  }
  if (!std::isfinite(c) || c < 0 || c > 1000) {
    return FieldError("mcts.c", "must be a finite number in [0, 1000]");
  }
  if (depth < 1 || depth > kMaxDepth) {
    return FieldError("mcts.depth", "must be in [1, " + std::to_string(kMaxDepth) + "], got " +
                                        std::to_string(depth));
  }
  if (!std::isfinite(gamma) || gamma <= 0 || gamma > 1) {
    return FieldError("mcts.gamma", "must be in (0, 1]");
  }
  if (budget == BudgetKind::kSimSteps && (sim_steps < 1 || sim_steps > kMaxSimStepsPerDecision)) {
    return FieldError("mcts.sim_steps",
                      "must be in [1, " + std::to_string(kMaxSimStepsPerDecision) + "]");
  }
  return {};
}

nlohmann::json ToJson(const MctsConfig& c) {
  return {{"iterations", c.iterations},
          {"c", c.c},
          {"depth", c.depth},
          {"gamma", c.gamma},
          {"seed", c.seed},
          {"normalize", c.normalize},
          {"budget", c.budget == BudgetKind::kIterations ? "iterations" : "sim_steps"},
          {"sim_steps", c.sim_steps},
          {"reuse", c.reuse},
          {"rollout", RolloutName(c.rollout)}};
}

Result<MctsConfig> MctsConfigFromJson(const nlohmann::json& j, const MctsConfig& base) {
  MctsConfig c = base;
  JsonReader r(j, "mcts");
  std::string budget = c.budget == BudgetKind::kIterations ? "iterations" : "sim_steps";
  Status s = r.Integer("iterations", c.iterations);
  if (s) s = r.Number("c", c.c);
  if (s) s = r.Integer("depth", c.depth);
  if (s) s = r.Number("gamma", c.gamma);
  if (s) s = r.Unsigned("seed", c.seed);
  if (s) s = r.Bool("normalize", c.normalize);
  if (s) s = r.String("budget", budget);
  if (s) s = r.Integer("sim_steps", c.sim_steps);
  if (s) s = r.Bool("reuse", c.reuse);
  std::string rollout(RolloutName(c.rollout));
  if (s) s = r.String("rollout", rollout);
  if (s) s = r.RejectUnknown();
  RA_TRY(s);
  if (budget == "iterations") {
    c.budget = BudgetKind::kIterations;
  } else if (budget == "sim_steps") {
    c.budget = BudgetKind::kSimSteps;
  } else {
    return FieldError("mcts.budget", "must be \"iterations\" or \"sim_steps\", got \"" + budget + "\"");
  }
  RA_ASSIGN_OR_RETURN(auto policy, RolloutFromName(rollout));
  c.rollout = policy;
  RA_TRY(c.Validate());
  return c;
}

}  // namespace ra::mcts
