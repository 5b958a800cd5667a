#include "mcts/mcts_config.h"

#include <utility>

namespace ra::mcts {

namespace {

constexpr std::pair<RolloutPolicy, std::string_view> kRollouts[] = {
    {RolloutPolicy::kRandom, "random"},
    {RolloutPolicy::kHold, "hold"},
    {RolloutPolicy::kPurePursuit, "pure_pursuit"},
    {RolloutPolicy::kGreedy, "greedy"},
};

constexpr std::pair<BudgetKind, std::string_view> kBudgets[] = {
    {BudgetKind::kIterations, "iterations"},
    {BudgetKind::kSimSteps, "sim_steps"},
};

constexpr std::pair<DecisionBudget, std::string_view> kDecisionBudgets[] = {
    {DecisionBudget::kFixed, "fixed"},
    {DecisionBudget::kAdaptive, "adaptive"},
};

using namespace ra::config;
using C = MctsConfig;

}  // namespace

const Table<MctsConfig>& MctsConfigFields() {
  static const Table<C> table = [] {
    Table<C> t = {
        Integer("iterations", &C::iterations, "", In(1, kMaxIterations), "K: search iterations per decision"),
        Number("c", &C::c, "", In(0, 1000), "exploration constant of 2·c·sqrt(2 ln N / n)"),
        Integer("depth", &C::depth, "steps", In(1, kMaxDepth),
                "H: planning horizon from the decision (tree + rollout)"),
        Number("gamma", &C::gamma, "", InLoOpen(0, 1), "discount of rewards along a simulation"),
        Integer("seed", &C::seed, "", Ge(0), "rollout RNG seed, mixed with each track seed"),
        Bool("normalize", &C::normalize,
             "rescale backed-up returns by the tree's running min/max (false is the paper's setting)"),
        Enum("budget", &C::budget, kBudgets, "what bounds a decision's search: `iterations` or `sim_steps`"),
        Integer("sim_steps", &C::sim_steps, "steps", In(1, kMaxSimStepsPerDecision),
                "simulator steps per decision when `budget` is `sim_steps` (checked only then)"),
        Bool("reuse", &C::reuse, "keep the played child's subtree for the next decision"),
        Enum("rollout", &C::rollout, kRollouts, "the policy that plays out a leaf (random is the paper's)"),
        Enum("decision_budget", &C::decision_budget, kDecisionBudgets,
             "`fixed`: every decision spends K iterations (the paper's); `adaptive`: a decision stops once its action is clear"),
        Integer("min_iterations", &C::min_iterations, "", In(1, kMaxIterations),
                "adaptive budget: no decision stops before this many iterations (checked only then)"),
        Number("stop_confidence", &C::stop_confidence, "", InOpen(0.5, 1),
               "adaptive budget: confidence at which the played action's mean must exceed every rival's"),
        Integer("stable_iterations", &C::stable_iterations, "", In(1, kMaxIterations),
                "adaptive budget: a decision also stops once its most visited action, with twice any rival's visits, has not changed for this many iterations"),
        Number("indifference", &C::indifference, "", In(0, 0.5),
               "adaptive budget: a decision also stops once no rival's mean exceeds the played action's by this share of the tree's value range (at stop_confidence; 0 turns the rule off)"),
    };
    for (Field<C>& f : t) {
      if (f.name == "sim_steps") f.checked_if = [](const C& c) { return c.budget == BudgetKind::kSimSteps; };
      if (f.name == "min_iterations" || f.name == "stop_confidence" || f.name == "stable_iterations" ||
          f.name == "indifference") {
        f.checked_if = [](const C& c) { return c.decision_budget == DecisionBudget::kAdaptive; };
      }
    }
    return t;
  }();
  return table;
}

std::string_view RolloutName(RolloutPolicy policy) { return NameOf(kRollouts, policy); }

std::string_view DecisionBudgetName(DecisionBudget budget) { return NameOf(kDecisionBudgets, budget); }

Result<RolloutPolicy> RolloutFromName(std::string_view name) {
  if (auto p = ValueOf(kRollouts, name)) return *p;
  return FieldError("mcts.rollout", AllowedMessage(NamesOf(kRollouts)) + ", got \"" + std::string(name) + "\"");
}

Status MctsConfig::Validate() const {
  RA_TRY(ValidateFields(MctsConfigFields(), *this, "mcts"));
  if (decision_budget == DecisionBudget::kAdaptive && budget != BudgetKind::kIterations) {
    return FieldError("mcts.decision_budget", "adaptive needs budget \"iterations\" (a K to stop before)");
  }
  return {};
}

nlohmann::json ToJson(const MctsConfig& c) { return config::ToJson(MctsConfigFields(), c); }

Result<MctsConfig> MctsConfigFromJson(const nlohmann::json& j, const MctsConfig& base) {
  RA_ASSIGN_OR_RETURN(MctsConfig c, config::FromJson(MctsConfigFields(), j, "mcts", base));
  // A sim_steps budget has no K to stop before: asking for it without naming a decision
  // budget means the fixed one (naming `adaptive` with it stays an error).
  if (j.is_object() && j.contains("budget") && !j.contains("decision_budget") && c.budget == BudgetKind::kSimSteps) {
    c.decision_budget = DecisionBudget::kFixed;
  }
  RA_TRY(c.Validate());
  return c;
}

}  // namespace ra::mcts
