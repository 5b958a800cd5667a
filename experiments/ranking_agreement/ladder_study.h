// The ranking-agreement study across difficulty ladders (issue 17): where the rewards
// differ, does the MCTS order agree with the order of DQN agents trained at each level,
// and does a reward that needs less planning also learn faster?
//
// Three steps: RunLadderStudy computes (plain structs: every episode's steps and |d|, the
// τ with bootstrap intervals, the cost), LadderStudyJson and LadderStudyMarkdown render
// results.json and results.md from that (ladder_study_report.cc).
#pragma once

#include <atomic>
#include <cmath>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "common/config_fields.h"
#include "common/error.h"
#include "experiments/ranking_agreement/compare.h"
#include "experiments/ranking_agreement/study.h"
#include "experiments/ranking_agreement/training_tasks.h"
#include "dqn/dqn_config.h"
#include "mcts/episode_tasks.h"
#include "mcts/rank.h"
#include "mcts/ladder.h"
#include "mcts/ladder_config.h"
#include "mcts/mcts_config.h"

namespace ra::experiments {

struct LadderStudyArgs {
  std::vector<std::string> specs;  // reward spec files
  mcts::LadderConfig speed_ladder;           // axis speed (no default: a study names its levels)
  mcts::LadderConfig budget_ladder{mcts::LadderAxis::kIterations, {5, 10, 20, 50, 200}, true};
  std::vector<std::int64_t> dqn_checkpoints = {25000, 50000, 100000, 200000};  // learning-speed side
  double budget_speed = 10.0;                // speed of the budget comparison, m/s
  int tracks = 20;
  std::uint64_t seed0 = 0;
  std::int64_t dqn_steps = 200000;
  int train_seeds = 5;
  std::string variant = "steering";
  // Observations stacked per network input (dqn frame_stack): 4 with variant "spec" is the
  // paper-faithful agent (its 10-number state, from which the steering angle can be inferred).
  int frame_stack = 1;
  // MCTS rollout policies to compare against the same agents; the first is the main one.
  std::vector<mcts::RolloutPolicy> rollouts = {mcts::RolloutPolicy::kRandom};
  int iterations = 200;
  int max_steps = 1000;
  int threads = 0;
  int bootstrap = 1000;
  std::string command_line;
};

// kInvalidArgument naming the field when the counts are out of range, a ladder is on the
// wrong axis or invalid, the checkpoints do not increase, or a rollout or variant is unknown.
Status ValidateLadderStudy(const LadderStudyArgs& args);

// The study as a job's config (the `study` job kind, docs/service.md and docs/config.md): the field
// table drives its JSON both ways, the docs' table and the OpenAPI schema. `specs`,
// `threads` and `command_line` are not part of it (the job's rewards, the worker's threads).
const config::Table<LadderStudyArgs>& LadderStudyFields();
nlohmann::json ToJson(const LadderStudyArgs& args);
// Absent keys keep the defaults; unknown keys, bad values and ValidateLadderStudy's
// failures are errors naming the field.
Result<LadderStudyArgs> LadderStudyArgsFromJson(const nlohmann::json& j);

// One side's episodes at one level: [reward][agent][track] (MCTS has one "agent").
struct LevelScores {
  std::vector<std::vector<std::vector<double>>> steps;
  std::vector<std::vector<std::vector<double>>> abs_d;
};

using Draw = std::vector<int>;  // resampled indices
Draw Identity(int n);

// Per-reward mean (over the drawn agents and tracks) of steps / max_steps and of |d|.
void LevelMeans(const LevelScores& x, const Draw& agents, const Draw& tracks, double max_steps,
                std::vector<double>& steps, std::vector<double>& abs_d);

struct TauCi {
  Comparison point;
  double lo = NAN, hi = NAN;  // percentile 95 % interval of τ on the orders
  int defined = 0;            // resamples where τ was defined
};

// The MCTS side for one rollout policy, and its agreement with the DQN side.
struct MctsSide {
  std::string rollout;
  std::vector<LevelScores> speed, budget;  // per level of each ladder
  std::shared_ptr<const mcts::LadderReport> speed_ladder, budget_ladder;
  // The speed ladder's whole ranking (its base config, easiest level and ladder): what the
  // learnability axis reads when a study job asks for it (docs/learnability.md).
  std::shared_ptr<const mcts::RankReport> speed_report;
  double speed_cpu_s = 0, budget_cpu_s = 0, one_ranking_cpu_s = 0;
  std::vector<TauCi> per_level;            // per speed level
  TauCi areas, budget_tau;                 // speed-ladder areas; iterations vs training budgets
};

struct LadderStudy {
  LadderStudyArgs args;
  std::vector<std::string> names;   // rewards, in order
  mcts::MctsConfig mcts;            // the main side's planner
  std::vector<MctsSide> sides;      // per rollout policy, the main one first
  std::vector<LevelScores> dqn_speed, dqn_budget;  // per speed level; per training budget
  double train_cpu_s = 0, eval_cpu_s = 0;           // summed CPU time of the agents' threads
  std::int64_t train_steps = 0;
  std::vector<double> level_train_cpu_s;            // per DQN level trained, in training order
  double total_cpu_s = 0;                           // MCTS episodes + DQN training + evaluation, CPU-s
};

// Where the study's work runs: the MCTS ladders' episodes and the DQN agents' trainings
// (empty: on args.threads threads here). Either way the study is the same apart from
// timings (the `*_cpu_s` fields).
struct LadderStudyExecutors {
  mcts::EpisodeExecutor episodes;
  TrainingExecutor trainings;
  const std::atomic<bool>* cancel = nullptr;  // set and true: the study stops with kCancelled
};

// The ranking of one ladder with one rollout policy (full grid: the agreement needs every
// level of every reward).
mcts::RankConfig StudyRankConfig(const LadderStudyArgs& args, mcts::RolloutPolicy rollout, bool budget_ladder);

// A DQN level the study trains every reward × seed at: the speed ladder's levels with
// dqn_steps, then each training budget at budget_speed (a budget equal to dqn_steps at a
// speed of the speed ladder reuses that level's agents and is not listed).
struct StudyDqnLevel {
  dqn::DqnConfig config;      // the variant at the level (env, steps); seed set per agent
  std::int64_t budget = -1;   // the training budget of the budget side; -1: a speed level
  std::string label;          // "30 m/s", "50000 steps"
};
Result<std::vector<StudyDqnLevel>> StudyDqnLevels(const LadderStudyArgs& args);

// Runs the study (ValidateLadderStudy first); `rewards` are the loaded args.specs.
Result<LadderStudy> RunLadderStudy(const LadderStudyArgs& args, const std::vector<StudyReward>& rewards,
                                   const ProgressFor& progress = {}, const LadderStudyExecutors& executors = {});

nlohmann::json LadderStudyJson(const LadderStudy& study);
std::string LadderStudyMarkdown(const LadderStudy& study);

}  // namespace ra::experiments
