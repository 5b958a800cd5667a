#include "cli/rank_learnability.h"

#include <cstdio>
#include <string>

#include <fmt/format.h>

namespace ra::cli {

void PrintLearnability(const nlohmann::json& report_json) {
  if (!report_json.contains("predicted_learner_order")) return;
  std::printf("learnability: can a learner pick this reward up? (share of states where k-step lookahead\n"
              "over random-rollout values picks an action the planner judges optimal; docs/learnability.md)\n");
  std::printf("%s", fmt::format("{:>4}  {:<18} {:>8} {:>9} {:>6} {:>6} {:>6} {:>7} {:>7} {:>8}\n", "pred",
                                "candidate", "planner", "eff.hor.", "k=1", "k=2", "k=4", "chance", "gap/se",
                                "CPU-s")
                        .c_str());
  int pred = 0;
  for (const auto& name : report_json["predicted_learner_order"]) {
    ++pred;
    for (const auto& row : report_json["ranking"]) {
      if (row["name"] != name || !row.contains("learnability")) continue;
      const auto& l = row["learnability"];
      const int kmax = report_json["learnability_config"]["max_k"];
      auto horizon = [&](int k) { return k > kmax ? fmt::format("> {}", kmax) : fmt::format("{}", k); };
      const std::string eh = fmt::format("{} [{}, {}]", horizon(l["effective_horizon"]),
                                         horizon(l["effective_horizon_ci95"][0]),
                                         horizon(l["effective_horizon_ci95"][1]));
      auto frac = [&](const char* k) {
        return l["greedy_fraction"].contains(k) ? fmt::format("{:.2f}", l["greedy_fraction"][k].get<double>())
                                                : std::string("-");
      };
      std::printf("%s", fmt::format("{:>4}  {:<18} {:>8} {:>9} {:>6} {:>6} {:>6} {:>7.2f} {:>7.1f} {:>8.2f}\n",
                                    pred, name.get<std::string>().substr(0, 18), row["rank"].get<int>(), eh,
                                    frac("1"), frac("2"), frac("4"), l["chance_fraction"].get<double>(),
                                    l["action_gap"].get<double>(), l["cpu_s"].get<double>())
                            .c_str());
    }
  }
  std::printf("%s\n", fmt::format("predicted learner order: {}", report_json["learner_order_rule"].get<std::string>())
                          .c_str());
}

}  // namespace ra::cli
