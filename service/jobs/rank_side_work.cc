#include "service/jobs/rank_side_work.h"

#include <algorithm>

#include <fmt/format.h>

#include "analysis/compare.h"
#include "mcts/mcts_policy.h"
#include "plots/distance_heatmap.h"
#include "service/jobs/compare_options.h"
#include "service/jobs/reward_check.h"
#include "service/wire/csv_cell.h"
#include "sim/episode.h"

namespace ra::service {

Result<nlohmann::json> FirstTrackPath(const mcts::Candidate& candidate, const mcts::RankConfig& config,
                                      const std::atomic<bool>* cancel) {
  sim::LaneEnv env = sim::LaneEnv::ForSeed(config.seed0, config.env, candidate.reward);
  mcts::MctsPolicy policy(config.mcts, -1, cancel);
  sim::EpisodeResult r = sim::RunEpisode(env, policy, {.record_trace = true});
  if (cancel != nullptr && cancel->load()) return MakeError(ErrorKind::kCancelled, "cancelled", "task cancelled");
  std::string csv;
  nlohmann::json xs = nlohmann::json::array(), ys = nlohmann::json::array();
  for (const auto& row : r.trace) {
    csv += fmt::format("{},{},{},{},{},{},{},{},{},{}\n", CsvCell(candidate.name), row.t, row.x, row.y, row.s, row.d,
                       row.psi, row.delta, row.action, row.reward);
    xs.push_back(row.x);
    ys.push_back(row.y);
  }
  return nlohmann::json{
      {"csv", std::move(csv)},
      {"path", {{"name", candidate.name}, {"steps", r.steps}, {"off_track", r.off_track}, {"x", xs}, {"y", ys}}},
      {"sim_steps", r.steps_taken + policy.planning_steps()}};
}

std::optional<nlohmann::json> FirstDecisionTree(const mcts::Candidate& candidate, const mcts::RankConfig& config,
                                                const std::atomic<bool>* cancel) {
  sim::LaneEnv env = sim::LaneEnv::ForSeed(config.seed0, config.env, candidate.reward);
  mcts::MctsPolicy policy(config.mcts, 0, cancel);
  env.Reset();
  policy.BeginEpisode(env);
  if (!env.done()) policy.Act(env);
  return policy.captured_tree();
}

// The comparison of the candidates before (not instead of) the search, on the ranking's
// environment, discount and first tracks at the synchronous route's defaults: well under
// a second for five rewards. The block is the summary; the full comparison is not
// repeated (a compare job gives it).
nlohmann::json RankAnalysis(const nlohmann::json& rewards, const mcts::RankConfig& config) {
  auto candidates = CandidatesFromEntries(rewards);
  if (!candidates) {
    return {{"analysis", {{"skipped", candidates.error().message}}}, {"svg", nullptr}, {"sim_steps", 0}};
  }
  const CompareBounds bounds = SyncCompareBounds();
  analysis::CompareOptions options;
  options.env = config.env;
  options.gamma = config.mcts.gamma;
  options.track_seed = config.seed0;
  options.tracks = std::min(config.tracks, bounds.default_tracks);
  options.transitions = bounds.default_transitions;
  options.bootstrap = bounds.default_bootstrap;
  const nlohmann::json full = analysis::ToJson(analysis::CompareCandidates(*candidates, options));
  nlohmann::json names = nlohmann::json::array(), tau = nlohmann::json::array();
  for (const auto& r : full.at("rewards")) {
    names.push_back(r.at("name"));
    tau.push_back(r.value("bank_tau", nlohmann::json()));
  }
  nlohmann::json equivalent = nlohmann::json::array();
  for (const auto& p : full.at("pairs")) {
    if (p.at("verdict") == "equivalent") {
      equivalent.push_back({{"a", p.at("a")}, {"b", p.at("b")}, {"kind", p.at("kind")}, {"reason", p.at("reason")}});
    }
  }
  const auto& d = full.at("distance");
  nlohmann::json block = {
      {"rewards", names},
      {"classes", full.at("classes")},
      {"equivalent", equivalent},
      {"distance", {{"matrix", d.at("matrix")}, {"ci95", {{"lo", d.at("ci95_lo")}, {"hi", d.at("ci95_hi")}}}}},
      {"bank_tau", tau},
      {"options", CompareOptionsJson(options)}};
  auto svg = plots::DistanceHeatmapSvg(full);
  return {{"analysis", std::move(block)},
          {"svg", svg ? nlohmann::json(std::move(*svg)) : nlohmann::json()},
          {"sim_steps", static_cast<std::int64_t>(CompareSimSteps(options))}};
}

RankSideSpecs MakeRankSideSpecs(const std::vector<mcts::Candidate>& candidates, const mcts::RankConfig& config,
                                bool analysis) {
  const nlohmann::json level = mcts::ToJson(config);  // without threads, as an episode task's
  RankSideSpecs specs;
  if (analysis && candidates.size() >= 2) specs.lead.push_back({{"task", "analysis"}, {"config", level}});
  for (const auto& cand : candidates) {
    specs.tail.push_back({{"task", "first_track"}, {"config", level}, {"candidate", cand.name}});
  }
  return specs;
}

std::optional<Result<nlohmann::json>> RunRankSideTask(const JobContext& ctx, const nlohmann::json& spec) {
  const std::string task = spec.is_object() && spec.contains("task") && spec.at("task").is_string()
                               ? spec.at("task").get<std::string>()
                               : "";
  if (task != "first_track" && task != "analysis") return std::nullopt;
  auto config = mcts::RankConfigFromJson(spec.value("config", nlohmann::json::object()));
  if (!config) return std::unexpected(config.error());
  if (task == "analysis") return RankAnalysis(ctx.config.at("rewards"), *config);
  if (!spec.contains("candidate") || !spec.at("candidate").is_string()) {
    return MakeError(ErrorKind::kInternal, "bad_task", "a first_track task needs a candidate");
  }
  const std::string name = spec.at("candidate").get<std::string>();
  auto compiled = CompileNamedEntry(ctx.config, name);
  if (!compiled) return std::unexpected(compiled.error());
  return FirstTrackPath({name, *compiled}, *config, ctx.control.cancel);
}

Result<std::vector<nlohmann::json>> SideTaskRunner::RunTasks(const std::vector<nlohmann::json>& specs,
                                                             const std::function<void(int finished)>& progress) {
  if (side_results_ || (side_.lead.empty() && side_.tail.empty())) return inner_.RunTasks(specs, progress);
  std::vector<nlohmann::json> all = side_.lead;
  all.insert(all.end(), specs.begin(), specs.end());
  all.insert(all.end(), side_.tail.begin(), side_.tail.end());
  const auto own = static_cast<std::int64_t>(specs.size());
  // The caller counts its own specs. Side tasks are claimed first (the analysis) and last
  // (the trajectories, each much shorter than an episode task), so the batch's count,
  // capped at the caller's, is done a little early rather than late: scaling it down
  // instead gave an ETA too long at the end, and a long poll in another process, which
  // re-reads after half the ETA, saw the job's end up to 0.2 s after it.
  RA_ASSIGN_OR_RETURN(auto results, inner_.RunTasks(all, [&](int finished) {
    if (progress) progress(static_cast<int>(std::min<std::int64_t>(own, finished)));
  }));
  const auto lead = static_cast<std::ptrdiff_t>(side_.lead.size());
  std::vector<nlohmann::json> side(std::make_move_iterator(results.begin()),
                                   std::make_move_iterator(results.begin() + lead));
  side.insert(side.end(), std::make_move_iterator(results.begin() + lead + own),
              std::make_move_iterator(results.end()));
  side_results_ = std::move(side);
  return std::vector<nlohmann::json>(std::make_move_iterator(results.begin() + lead),
                                     std::make_move_iterator(results.begin() + lead + own));
}

}  // namespace ra::service
