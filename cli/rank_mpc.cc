#include "cli/rank_mpc.h"

namespace ra::cli {

Status AttachMpcReference(nlohmann::json& report_json, const mcts::RankReport& report,
                          const std::vector<baselines::ReferenceCandidate>& candidates,
                          const baselines::ReferenceOptions& options,
                          const RunControl& control) {
  const mcts::RankConfig& rc = report.config;
  RA_ASSIGN_OR_RETURN(auto reference, baselines::SolveReference(rc.env, rc.seed0, rc.tracks, candidates, options, control));
  auto index_of = [&candidates](const std::string& name) {
    for (std::size_t i = 0; i < candidates.size(); ++i) {
      if (candidates[i].name == name) return static_cast<int>(i);
    }
    return -1;
  };
  if (report_json.contains("ranking") && report_json["ranking"].is_array()) {
    for (std::size_t r = 0; r < report.ranking.size() && r < report_json["ranking"].size(); ++r) {
      const sim::PolicyStats& stats = report.ranking[r].stats;
      const int c = index_of(stats.name);
      if (c < 0) continue;
      report_json["ranking"][r]["mpc"] = baselines::ToJson(baselines::CompareToReference(reference, c, stats));
    }
  }
  report_json["mpc_reference"] = baselines::ToJson(reference);
  return {};
}

}  // namespace ra::cli
