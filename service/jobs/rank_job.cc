// `rank` jobs: mcts::Rank over the job's candidates (docs/mcts.md). Artifacts: the detailed
// report (per-episode vectors), the ranking as CSV, every candidate's trajectory on the
// first evaluation track, and the winner's search tree at its first decision. With two
// candidates or more, the reward analysis of docs/analysis.md too (unless "analysis":
// false): classes, the distance matrix and the bank's tau in the result's "analysis",
// the heatmap as distance.svg. With "learnability": true, the learnability axis of
// docs/learnability.md beside the planner's, as `rank --learnability` attaches it.

#include <algorithm>
#include <memory>
#include <optional>

#include <fmt/format.h>

#include "baselines/reference_policies.h"
#include "learnability/rank_axis.h"
#include "mcts/rank.h"
#include "service/jobs/episode_task_executor.h"
#include "service/jobs/job_kind.h"
#include "service/jobs/job_work.h"
#include "service/jobs/rank_side_work.h"
#include "service/jobs/reward_check.h"
#include "service/jobs/work_caps.h"
#include "service/wire/csv_cell.h"
#include "service/wire/json_text.h"

namespace ra::service {
namespace {

std::string RankingCsv(const mcts::RankReport& report) {
  std::string out =
      "rank,name,mean_steps,ci95_lo,ci95_hi,median_steps,success_rate,mean_abs_d,mean_abs_psi,"
      "mean_return,episodes,sim_steps,separated_from_next\n";
  for (const auto& row : report.ranking) {
    const auto& s = row.stats;
    out += fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{}\n", row.rank, CsvCell(s.name), s.mean_steps,
                       s.ci95.lo, s.ci95.hi, s.median_steps, s.success_rate, s.mean_abs_d,
                       s.mean_abs_psi, s.mean_return, s.episodes, s.sim_steps,
                       row.separated_from_next ? "true" : "false");
  }
  return out;
}

// The engine's own config: the generic keys and the service's "analysis" switch removed.
nlohmann::json EngineConfig(const nlohmann::json& config) {
  nlohmann::json j = WithoutGenericKeys(config);
  j.erase("analysis");
  j.erase("learnability");
  return j;
}

// A normalised config holds "analysis" only when it is false, so that the configs (and
// cache keys) of rank jobs that leave it out are what they were before it existed.
bool AnalysisWanted(const nlohmann::json& config) { return config.value("analysis", true); }

// Likewise "learnability" is in a normalised config only when true.
bool LearnabilityWanted(const nlohmann::json& config) { return config.value("learnability", false); }

class RankKind final : public JobKind {
 public:
  std::string_view Name() const override { return "rank"; }
  int MinRewards() const override { return 1; }
  int MaxRewards() const override { return mcts::kMaxCandidates; }

  // The shared caps (fields, total work, the environment's sense) are AdmitWork's, on
  // DeclareWork below.
  Result<nlohmann::json> Normalize(const nlohmann::json& request, const JobLimits&) const override {
    if (request.contains("analysis") && !request["analysis"].is_boolean()) {
      return FieldError("analysis", "must be a boolean (false: no reward analysis in the result)");
    }
    if (request.contains("learnability") && !request["learnability"].is_boolean()) {
      return FieldError("learnability", "must be a boolean (true: the learnability axis in the result)");
    }
    RA_ASSIGN_OR_RETURN(auto config, mcts::RankConfigFromJson(EngineConfig(request)));
    nlohmann::json normalised = mcts::ToJson(config);
    if (!AnalysisWanted(request)) normalised["analysis"] = false;
    if (LearnabilityWanted(request)) normalised["learnability"] = true;
    return normalised;
  }

  Status DeclareWork(const nlohmann::json& config, JobWork& work) const override {
    RA_ASSIGN_OR_RETURN(auto rank, mcts::RankConfigFromJson(EngineConfig(config)));
    work.rankings.push_back({rank, static_cast<int>(config.at("rewards").size()), 1, "", LearnabilityWanted(config)});
    return {};
  }

  Result<JobOutput> Run(const JobContext& ctx) const override {
    RA_ASSIGN_OR_RETURN(auto config, mcts::RankConfigFromJson(EngineConfig(ctx.config)));
    config.threads = ctx.threads;
    std::vector<mcts::Candidate> candidates;
    for (const auto& entry : ctx.config.at("rewards")) {
      RA_ASSIGN_OR_RETURN(auto compiled, CompileEntry(entry));
      candidates.push_back({entry.at("name").get<std::string>(), compiled});
    }
    mcts::EpisodeExecutor executor;
    std::optional<SideTaskRunner> side;
    if (ctx.tasks != nullptr) {
      side.emplace(*ctx.tasks, MakeRankSideSpecs(candidates, config, AnalysisWanted(ctx.config)));
      executor = EpisodeTaskExecutor(*side);
    }
    RA_ASSIGN_OR_RETURN(auto report,
                        mcts::Rank(candidates, config, ctx.control, baselines::StandardReferences(), executor));
    // The side work's results when it ran as tasks; else it runs here, below.
    const std::vector<nlohmann::json> no_side;
    const std::vector<nlohmann::json>& side_results = side && side->side_results() ? *side->side_results() : no_side;
    const bool analysis_ran = !side_results.empty() && AnalysisWanted(ctx.config) && candidates.size() >= 2;
    JobOutput out;
    out.result = mcts::ToJson(report, false);
    out.sim_steps = report.sim_steps;
    if (LearnabilityWanted(ctx.config) && !ctx.control.Cancelled()) {
      std::vector<learnability::LearnabilityCandidate> learn;
      for (const auto& cand : candidates) learn.push_back({cand.name, cand.reward});
      RA_TRY(learnability::AttachLearnability(out.result, report, learn, {}, ctx.control.cancel));
      for (const auto& row : out.result.at("ranking")) {
        if (row.contains("learnability")) out.sim_steps += row["learnability"].at("sim_steps").get<std::int64_t>();
      }
    }
    out.artifacts.push_back({"report.json", "report", "application/json", DumpJson(mcts::ToJson(report, true)), ""});
    out.artifacts.push_back({"ranking.csv", "report", "text/csv", RankingCsv(report), ""});
    AddFirstTrackArtifacts(candidates, config, report, ctx, side_results, analysis_ran ? 1 : 0, out);
    if (AnalysisWanted(ctx.config) && !ctx.control.Cancelled()) {
      // The ranked candidates only: one whose reward was not finite (report.failed) has
      // no distance to the others.
      nlohmann::json ranked = nlohmann::json::array();
      for (const auto& entry : ctx.config.at("rewards")) {
        const std::string name = entry.at("name").get<std::string>();
        if (std::ranges::any_of(report.ranking, [&](const auto& row) { return row.stats.name == name; })) {
          ranked.push_back(entry);
        }
      }
      // The task analysed every candidate: its result holds when none failed.
      if (ranked.size() >= 2) {
        AddAnalysis(analysis_ran && ranked.size() == candidates.size() ? side_results.front()
                                                                          : RankAnalysis(ranked, config),
                    out);
      }
    }
    return out;
  }

  // {"config": a level's RankConfig, "candidate": name, "first", "count"} → the episodes'
  // records (mcts/episode_tasks.h), on ctx.threads threads.
  Result<nlohmann::json> RunTask(const JobContext& ctx, const nlohmann::json& spec) const override {
    if (auto side = RunRankSideTask(ctx, spec)) return std::move(*side);
    return RunEpisodeTask(ctx, spec);
  }

 private:
  // Every candidate's trajectory on the first evaluation track (from the side tasks'
  // results from index `first` on, or run here: deterministic, the same episodes as in
  // the ranking), and the winner's tree at its first decision.
  static void AddFirstTrackArtifacts(const std::vector<mcts::Candidate>& candidates,
                                     const mcts::RankConfig& config, const mcts::RankReport& report,
                                     const JobContext& ctx, const std::vector<nlohmann::json>& side_results,
                                     std::size_t first, JobOutput& out) {
    const std::string winner = report.ranking.empty() ? "" : report.ranking.front().stats.name;
    std::string csv = "candidate,t,x,y,s,d,psi,delta,action,reward\n";
    nlohmann::json paths = nlohmann::json::array();
    for (std::size_t i = 0; i < candidates.size(); ++i) {
      if (ctx.control.Cancelled()) return;
      nlohmann::json one;
      if (first + i < side_results.size()) {
        one = side_results[first + i];
      } else {
        auto local = FirstTrackPath(candidates[i], config, ctx.control.cancel);
        if (!local) return;  // cancelled
        one = std::move(*local);
      }
      csv += one.at("csv").get<std::string>();
      paths.push_back(std::move(one.at("path")));
      out.sim_steps += one.at("sim_steps").get<std::int64_t>();
    }
    std::optional<nlohmann::json> tree;
    for (const auto& cand : candidates) {
      if (cand.name == winner) tree = FirstDecisionTree(cand, config, ctx.control.cancel);
    }
    out.artifacts.push_back({"trajectories.csv", "trajectory", "text/csv", std::move(csv), ""});
    out.artifacts.push_back({"trajectories.json", "trajectory", "application/json",
                             DumpJson({{"seed", config.seed0}, {"paths", paths}}), ""});
    if (tree && !ctx.control.Cancelled()) {
      out.artifacts.push_back({"tree.json", "tree", "application/json",
                               DumpJson({{"candidate", winner}, {"seed", config.seed0}, {"tree", *tree}}), ""});
    }
  }

  // The analysis unit's result (rank_side_work.h) into the result and the artifacts.
  static void AddAnalysis(const nlohmann::json& unit, JobOutput& out) {
    out.result["analysis"] = unit.at("analysis");
    out.sim_steps += unit.at("sim_steps").get<std::int64_t>();
    if (unit.at("svg").is_string()) {
      out.artifacts.push_back({"distance.svg", "report", "image/svg+xml", unit.at("svg").get<std::string>(), ""});
    }
  }
};

}  // namespace

void RegisterRankKind(JobKindRegistry& registry) { registry.Add(std::make_shared<RankKind>()); }

}  // namespace ra::service

