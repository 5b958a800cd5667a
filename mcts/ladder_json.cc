// The JSON form of a ladder's result (next to the usual ranking fields).
#include "mcts/ladder.h"

namespace ra::mcts {
namespace {

nlohmann::json LevelValue(LadderAxis axis, double level) {
  return axis == LadderAxis::kIterations ? nlohmann::json(static_cast<int>(level)) : nlohmann::json(level);
}

nlohmann::json OrNull(LadderAxis axis, const std::optional<double>& level) {
  return level ? LevelValue(axis, *level) : nlohmann::json(nullptr);
}

}  // namespace

nlohmann::json ToJson(const LadderReport& ladder, bool detail) {
  const LadderAxis axis = ladder.config.axis;
  nlohmann::json candidates = nlohmann::json::array();
  nlohmann::json order = nlohmann::json::array();
  for (const LadderCandidate& c : ladder.candidates) {
    nlohmann::json levels = nlohmann::json::array();
    for (std::size_t i = 0; i < c.levels.size(); ++i) {
      const nlohmann::json level = LevelValue(axis, ladder.config.levels[i]);
      if (c.levels[i]) {
        nlohmann::json row = ToJson(*c.levels[i], detail);
        row["level"] = level;
        levels.push_back(std::move(row));
      } else {
        levels.push_back({{"level", level}, {"skipped", true}});
      }
    }
    candidates.push_back({{"name", c.name},
                          {"auc", c.auc},
                          {"auc_ci95", {c.auc_ci95.lo, c.auc_ci95.hi}},
                          {"auc_is_upper_bound", c.auc_is_upper_bound},
                          {"hardest_passed", OrNull(axis, c.hardest_passed)},
                          {"stopped_after", OrNull(axis, c.stopped_after)},
                          {"levels", levels}});
    order.push_back(c.name);
  }
  nlohmann::json j = ToJson(ladder.config);
  j["candidates"] = candidates;
  j["order"] = order;
  j["separated_from_next"] = ladder.separated_from_next;
  j["clearly_failed_bound"] = kClearlyFailedBound;
  j["pass_success_rate"] = kPassSuccessRate;
  j["episodes_run"] = ladder.episodes_run;
  j["episodes_full_grid"] = ladder.episodes_full_grid;
  j["sim_steps"] = ladder.sim_steps;
  return j;
}

}  // namespace ra::mcts
