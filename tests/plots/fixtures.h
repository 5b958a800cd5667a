// Small hand-made inputs for the renderers, shaped like the engines' JSON.
#pragma once

#include <string>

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
