// Small hand-made inputs for the renderers, shaped like the engines' JSON.
#pragma once

#include <algorithm>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace ra::plots::testing {

inline constexpr const char* kEvilName = "<img src=x onerror=alert(1)>";

// mcts::ToJson(RankReport) with `candidates` rows (the second named kEvilName).
inline nlohmann::json RankReportJson(int candidates, bool with_mpc = false) {
  nlohmann::json ranking = nlohmann::json::array();
  for (int i = 0; i < candidates; ++i) {
    const double mean = 180.0 - 25.0 * i;
    nlohmann::json row = {{"name", i == 1 ? std::string(kEvilName) : "paper_r" + std::to_string(i + 1)},
                          {"rank", i + 1},
                          {"mean_steps", mean},
                          {"ci95", {mean - 12, mean + 9}},
                          {"median_steps", mean},
                          {"success_rate", 0.5},
                          {"mean_abs_d", 0.3},
                          {"mean_abs_psi", 0.05},
                          {"mean_return", 12.5},
                          {"episodes", 3},
                          {"sim_steps", 1000},
                          {"wall_s", 0.1},
                          {"separated_from_next", i % 2 == 0},
                          {"settled_early", false}};
    if (with_mpc) row["mpc"] = {{"steps_in_lane", 200}, {"return", 40.0}};
    ranking.push_back(row);
  }
  return {{"ranking", ranking},
          {"references",
           {{{"name", "hold"}, {"mean_steps", 35.0}, {"ci95", {30, 40}}},
            {{"name", "pure-pursuit"}, {"mean_steps", 195.0}, {"ci95", {190, 200}}}}},
          {"adaptive", {{"enabled", false}}},
          {"config", {{"env", {{"max_steps", 200}}}, {"tracks", {{"seed", 18446744073709551ull}, {"count", 3}}}}},
          {"wall_s", 1.0},
          {"sim_steps", 12345}};
}

// mcts::ToJson(RankReport) with a speed ladder over 10, 30, 50 m/s: `candidates`
// candidates (the second named kEvilName); the last one clearly fails 30 m/s and skips
// 50 m/s (early stop).
inline nlohmann::json LadderReportJson(int candidates) {
  const std::vector<double> speeds = {10, 30, 50};
  nlohmann::json cands = nlohmann::json::array();
  nlohmann::json order = nlohmann::json::array();
  nlohmann::json separated = nlohmann::json::array();
  for (int i = 0; i < candidates; ++i) {
    const bool stops = i == candidates - 1 && candidates > 1;
    const std::string name = i == 1 ? std::string(kEvilName) : "paper_r" + std::to_string(i + 1);
    nlohmann::json levels = nlohmann::json::array();
    for (std::size_t k = 0; k < speeds.size(); ++k) {
      if (stops && k == 2) {
        levels.push_back({{"level", speeds[k]}, {"skipped", true}});
        continue;
      }
      const double mean = 200.0 - 40.0 * static_cast<double>(k) * (1 + i);
      levels.push_back({{"level", speeds[k]}, {"name", name}, {"rank", i + 1}, {"mean_steps", mean},
                        {"ci95", {mean - 15, std::min(200.0, mean + 10)}}, {"median_steps", mean},
                        {"success_rate", mean >= 200 ? 1.0 : 0.25}, {"mean_abs_d", 0.2 + 0.1 * i},
                        {"episodes", 4}, {"sim_steps", 800}, {"separated_from_next", true}});
    }
    cands.push_back({{"name", name},
                     {"auc", 0.9 - 0.2 * i},
                     {"auc_ci95", {0.85 - 0.2 * i, 0.95 - 0.2 * i}},
                     {"auc_is_upper_bound", stops},
                     {"hardest_passed", i == 0 ? nlohmann::json(10.0) : nlohmann::json(nullptr)},
                     {"stopped_after", stops ? nlohmann::json(30.0) : nlohmann::json(nullptr)},
                     {"levels", levels}});
    order.push_back(name);
    if (i + 1 < candidates) separated.push_back(i != 0);
  }
  nlohmann::json report = RankReportJson(candidates);
  report["ladder"] = {{"axis", "speed"}, {"levels", speeds}, {"early_stop", true}, {"candidates", cands},
                      {"order", order}, {"separated_from_next", separated}, {"clearly_failed_bound", 0.5},
                      {"pass_success_rate", 0.95}, {"episodes_run", 4 * (3 * candidates - 1)},
                      {"episodes_full_grid", 12 * candidates}, {"sim_steps", 12345}};
  return report;
}

// A search tree: a root with `fanout` children per node down to `depth`.
inline nlohmann::json TreeJson(int depth, int fanout = 3) {
  nlohmann::json nodes = nlohmann::json::array();
  nodes.push_back({{"id", 0}, {"parent", -1}, {"action", -1}, {"visits", 1}, {"mean_value", 0.0}, {"terminal", false}});
  std::vector<int> frontier = {0};
  for (int d = 1; d <= depth; ++d) {
    std::vector<int> next;
    for (int p : frontier) {
      for (int a = 0; a < fanout; ++a) {
        const int id = static_cast<int>(nodes.size());
        nodes.push_back({{"id", id}, {"parent", p}, {"action", a}, {"visits", 1 + (depth - d) * (a + 1)},
                         {"mean_value", 0.5 * a}, {"terminal", d == depth && a == 2}});
        next.push_back(id);
      }
    }
    frontier = next;
  }
  // Root visits = everything below it, so size scales make sense.
  nodes[0]["visits"] = static_cast<int>(nodes.size());
  return {{"step", 20}, {"chosen_action", 1}, {"nodes", nodes}};
}

}  // namespace ra::plots::testing
