#include "learnability/rank_axis.h"

#include "learnability/learner_order.h"
#include "mcts/ladder.h"

namespace ra::learnability {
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
                          const std::vector<LearnabilityCandidate>& candidates, LearnabilityConfig config,
                          const std::atomic<bool>* cancel) {
  config.threads = report.config.threads;
  std::vector<LearnerRow> rows;
  for (std::size_t i = 0; i < report.ranking.size(); ++i) {
    const mcts::RankedRow& row = report.ranking[i];
    const LearnabilityCandidate* cand = nullptr;
    for (const LearnabilityCandidate& c : candidates) {
      if (c.name == row.stats.name) cand = &c;
    }
    if (cand == nullptr) continue;
    if (cancel != nullptr && cancel->load()) return MakeError(ErrorKind::kCancelled, "cancelled", "cancelled");
    RA_ASSIGN_OR_RETURN(auto l, Measure(cand->reward, report.config.env, report.config.mcts, report.config.seed0,
                                        report.config.tracks, config));
    report_json["ranking"][i]["learnability"] = ToJson(l);
    report_json["ranking"][i]["learnability"].erase("config");
    rows.push_back({row.stats.name, Achievability(report, row), PlannerAbsD(report, row), row.rank});
  }
  report_json["predicted_learner_order"] = PredictedLearnerOrder(rows);
  report_json["learner_order_rule"] = LearnerOrderRule();
  report_json["learnability_config"] = ToJson(config);
  return {};
}

}  // namespace ra::learnability
