// A rank job's work beside its ranking (docs/scale-out.md, "Short jobs"): every
// candidate's trajectory on the first evaluation track and the reward analysis. Neither
// depends on the ranking's outcome (the analysis only on which candidates failed, which
// is rare), so on a job split into tasks they go out with the ranking's first batch of
// episodes and run on any worker instead of on the coordinator after the last episode,
// while the other workers would idle. Each unit is a pure function of (job config, unit),
// so a job gives the same result whether a unit ran as a task or here.
#pragma once

#include <atomic>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "common/error.h"
#include "mcts/rank.h"
#include "service/jobs/job_kind.h"

namespace ra::service {

// The candidate's episode on the first track with traces on: {"csv": its rows of
// trajectories.csv, "path": its entry of trajectories.json, "sim_steps": the episode's and
// its search's steps}. kCancelled when `cancel` turned true meanwhile.
Result<nlohmann::json> FirstTrackPath(const mcts::Candidate& candidate, const mcts::RankConfig& config,
                                      const std::atomic<bool>* cancel);

// The search tree of the candidate's first decision on the first track: what the same
// episode captures at step 0 (the later decisions do not change it), at one decision's cost.
std::optional<nlohmann::json> FirstDecisionTree(const mcts::Candidate& candidate, const mcts::RankConfig& config,
                                                const std::atomic<bool>* cancel);

// The reward analysis of `rewards` (job config entries) on the ranking's environment:
// {"analysis": the result's block, "svg": distance.svg or null, "sim_steps"}.
nlohmann::json RankAnalysis(const nlohmann::json& rewards, const mcts::RankConfig& config);

// Task specs of the side work: `lead`, the analysis of every candidate (when `analysis`
// and there are two or more: the longest unit, about two episode tasks, so it goes before
// the episodes), and `tail`, one per candidate's trajectory (about one episode each, so
// they go after them: the batch ends with short units and no worker idles long beside
// the last one).
struct RankSideSpecs {
  std::vector<nlohmann::json> lead;
  std::vector<nlohmann::json> tail;
};
RankSideSpecs MakeRankSideSpecs(const std::vector<mcts::Candidate>& candidates, const mcts::RankConfig& config,
                                bool analysis);

// Runs a side spec (its "task" is "first_track" or "analysis"); nullopt for any other
// spec (an episode task).
std::optional<Result<nlohmann::json>> RunRankSideTask(const JobContext& ctx, const nlohmann::json& spec);

// Passes the ranking's batches on to `inner`, adding the side specs to the first one; their
// results are kept apart (side_results: lead then tail), so the ranking sees only its own.
class SideTaskRunner final : public TaskRunner {
 public:
  SideTaskRunner(TaskRunner& inner, RankSideSpecs side) : inner_(inner), side_(std::move(side)) {}

  Result<std::vector<nlohmann::json>> RunTasks(const std::vector<nlohmann::json>& specs,
                                               const std::function<void(int finished)>& progress) override;
  int ItemsPerTask() const override { return inner_.ItemsPerTask(); }

  // The side specs' results in their order, once a batch carried them.
  const std::optional<std::vector<nlohmann::json>>& side_results() const { return side_results_; }

 private:
  TaskRunner& inner_;
  RankSideSpecs side_;
  std::optional<std::vector<nlohmann::json>> side_results_;
};

}  // namespace ra::service
