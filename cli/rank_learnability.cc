#include "cli/rank_learnability.h"

#include <cstdio>

#include <fmt/format.h>

#include "learnability/learner_order.h"
#include "mcts/ladder.h"

namespace ra::cli {
namespace {

// The planner's achievement in [0, 1]: the ladder area when there is a ladder (the
// report's ranking is then only its easiest level), else mean steps over max_steps.
double Achievability(const mcts::RankReport& report, const mcts::RankedRow& row) {
  if (report.ladder) {
    for (const mcts::LadderCandidate& c : report.ladder->candidates) {
      if (c.name == row.stats.name) return c.auc;
    }
  }
  return row.stats.mean_steps / static_cast<double>(report.config.env.max_steps);
}

// The planner's mean |d|: over the ladder's levels when there is a ladder (as the rule was
// chosen on the areas, docs/learnability.md), else the ranking's.
double PlannerAbsD(const mcts::RankReport& report, const mcts::RankedRow& row) {
  if (!report.ladder) return row.stats.mean_abs_d;
  double sum = 0;
  int levels = 0;
  for (const auto& level : report.ladder->levels) {
    if (!level) continue;
    for (const mcts::RankedRow& r : level->ranking) {
      if (r.stats.name != row.stats.name) continue;
      sum += r.stats.mean_abs_d;
      ++levels;
    }
  }
  return levels > 0 ? sum / levels : row.stats.mean_abs_d;
}

}  // namespace

Status AttachLearnability(nlohmann::json& report_json, const mcts::RankReport& report,
                          const std::vector<LearnabilityCandidate>& candidates,
                          learnability::LearnabilityConfig config) {
  config.threads = report.config.threads;
  std::vector<learnability::LearnerRow> rows;
  for (std::size_t i = 0; i < report.ranking.size(); ++i) {
    const mcts::RankedRow& row = report.ranking[i];
    const LearnabilityCandidate* cand = nullptr;
    for (const LearnabilityCandidate& c : candidates) {
      if (c.name == row.stats.name) cand = &c;
    }
    if (cand == nullptr) continue;
    RA_ASSIGN_OR_RETURN(auto l, learnability::Measure(cand->reward, report.config.env, report.config.mcts,
                                                      report.config.seed0, report.config.tracks, config));
    report_json["ranking"][i]["learnability"] = learnability::ToJson(l);
    report_json["ranking"][i]["learnability"].erase("config");
    rows.push_back({row.stats.name, Achievability(report, row), PlannerAbsD(report, row), row.rank});
  }
  report_json["predicted_learner_order"] = learnability::PredictedLearnerOrder(rows);
  report_json["learner_order_rule"] = learnability::LearnerOrderRule();
  report_json["learnability_config"] = learnability::ToJson(config);
  return {};
}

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
