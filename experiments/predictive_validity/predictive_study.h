// The predictive-validity study (issue 25 item 4, docs/learnability.md "The
// predictive-validity study"): on a set of rewards, how well does each cheap predictor —
// the planner's steps, |d| and order, the ladder area, the effective horizon, the action
// gap, the combined rule (learnability/learner_order.h) and a short training probe —
// order the rewards as trained DQN agents do, per speed level and on the ladder areas,
// and at what CPU cost?
//
// Two stages, so that a rule can be re-scored on stored measurements without training
// again: RunPredictiveStudy measures (PredictiveRaw: per reward and level, what each
// predictor and the agents gave and cost), ScorePredictive turns that into Kendall τ-b
// and Spearman ρ with bootstrap intervals over rewards; predictive_report.cc renders
// results.json and results.md, predictive_plots.cc the scatter plots.
#pragma once

#include <atomic>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "common/config_fields.h"
#include "common/error.h"
#include "experiments/predictive_validity/rank_correlation.h"
#include "experiments/ranking_agreement/study.h"
#include "experiments/ranking_agreement/training_tasks.h"
#include "mcts/episode_tasks.h"
#include "learnability/learnability_config.h"
#include "mcts/mcts_config.h"

namespace ra::experiments {

struct PredictiveArgs {
  std::vector<std::string> specs;         // reward spec files
  std::vector<double> speeds = {10, 30, 50};  // levels, m/s (at least two: the areas need them)
  int tracks = 10;                        // evaluation tracks shared by every side (seeds seed0…)
  std::uint64_t seed0 = 0;
  std::int64_t dqn_steps = 40000;         // training steps per agent
  int train_seeds = 3;
  // The probe is the same training evaluated after this share of its steps (rounded down
  // to the trainer's 1000-step progress interval, at least 1000).
  double probe_fraction = 0.05;
  bool paper_agent = true;                // also train the paper-faithful agent at paper_speed
  double paper_speed = 10;                // m/s, one of `speeds`
  int paper_frame_stack = 4;              // variant "spec" with this many stacked frames
  // The planner, pinned field by field (PinnedPlanner): the study's numbers must not move
  // when the ranking's defaults do.
  int iterations = 200;                   // K
  int depth = 30;                         // H, steps
  double gamma = 0.99;
  mcts::RolloutPolicy rollout = mcts::RolloutPolicy::kRandom;
  learnability::LearnabilityConfig learnability;  // its tracks are capped at `tracks`
  int max_steps = 1000;
  int threads = 0;                        // 0 = all cores; the numbers do not depend on it
  int bootstrap = 1000;                   // reward resamples per interval
  // Non-empty: the agents (DQN, probe, paper agent) are not trained but taken from this
  // earlier results.json of the same rewards, levels, tracks and training config, so a
  // planner setting can be compared against the same agents (docs/learnability.md,
  // "One objective on both sides").
  std::string agents_from;
  std::string command_line;
};

// kInvalidArgument naming the field.
Status ValidatePredictive(const PredictiveArgs& args);

// The study as a `study` job's config ("kind": "predictive-validity", docs/config.md
// PredictiveStudyConfig): the CLI's flags as fields. `specs`, `threads`, `agents_from` and
// `command_line` are not part of it (the job's rewards, the worker's threads).
const config::Table<PredictiveArgs>& PredictiveStudyFields();
nlohmann::json ToJson(const PredictiveArgs& args);
// Absent keys keep the defaults; unknown keys, bad values and ValidatePredictive's
// failures (but the reward count, the job's) are errors naming the field.
Result<PredictiveArgs> PredictiveArgsFromJson(const nlohmann::json& j);

// The planner config the study uses: every field set here, none left to MctsConfig's
// defaults (fixed per-decision budget K, horizon H, γ, rollout policy, c, normalisation).
mcts::MctsConfig PinnedPlanner(const PredictiveArgs& args);
// The probe's step: probe_fraction × dqn_steps, rounded down to 1000, at least 1000.
std::int64_t ProbeStep(const PredictiveArgs& args);

// One reward at one level: every predictor's raw value and cost, and the agents' scores.
struct RewardLevel {
  double planner_steps = 0;      // mean over tracks, steps
  double planner_abs_d = 0;      // mean over tracks of the episode's mean |d|, m
  double planner_cpu_s = 0;      // the reward's planner episodes, thread CPU-s
  int effective_horizon = 0;     // learnability (max_k + 1 = beyond max_k)
  double greedy_fraction_1 = 0;  // share of states solved at k = 1
  double action_gap = 0;         // random-policy gap over its noise
  double learnability_cpu_s = 0;
  std::vector<double> dqn_steps, dqn_abs_d;      // per training seed, mean over tracks
  std::vector<double> probe_steps, probe_abs_d;  // per training seed, the probe's
  double train_cpu_s = 0;        // all seeds' trainings (their probes included), CPU-s
  double probe_cpu_s = 0;        // all seeds' trainings up to the probe plus its evaluation
  std::vector<double> paper_steps, paper_abs_d;  // the paper-faithful agent (paper level only)
  double paper_train_cpu_s = 0;
};

struct PredictiveRaw {
  PredictiveArgs args;
  std::vector<std::string> names;                // rewards, in input order
  std::vector<std::vector<RewardLevel>> levels;  // [level][reward]
  double total_cpu_s = 0;
};

// Where the study's work runs: every planner ranking's episodes and every agent's
// training (empty: on args.threads threads here); the learnability measurement runs here.
// Either way the study is the same apart from the `*_cpu_s` fields.
struct PredictiveExecutors {
  mcts::EpisodeExecutor episodes;
  TrainingExecutor trainings;
  const std::atomic<bool>* cancel = nullptr;  // set and true: the study stops with kCancelled
};

// Measures every reward at every level (ValidatePredictive first). With `agents` (the
// raw measurements read from args.agents_from) the agents' fields are copied from it
// instead of trained; kInvalidArgument when its rewards or training config differ.
Result<PredictiveRaw> RunPredictiveStudy(const PredictiveArgs& args, const std::vector<StudyReward>& rewards,
                                         const ProgressFor& progress = {}, const PredictiveRaw* agents = nullptr,
                                         const PredictiveExecutors& executors = {});

// The agents the study trains, in the order it trains them (steering per level with its
// probe, then the paper-faithful agent): what a job's work caps count.
Result<std::vector<TrainingUnit>> PredictiveTrainingUnits(const PredictiveArgs& args, int rewards);

// The predictors, in report order: "planner_order" (the ranking: steps, then |d|),
// "planner_steps", "planner_abs_d", "ladder_area", "effective_horizon", "action_gap",
// "combined" (the learner-order rule), "probe".
const std::vector<std::string>& PredictorNames();

// One column of the table: a level ("10 m/s") or the areas.
struct ScoredLevel {
  std::string label;
  std::string target;                            // "steering DQN" or "paper agent (spec, 4 frames)"
  std::vector<double> trained;                   // per reward, higher = better (−rank of the strict order)
  std::map<std::string, std::vector<double>> predicted;  // per predictor, per reward, higher = better
  std::map<std::string, RankAgreement> agreement;
  std::map<std::string, double> cpu_s;           // per predictor, mean per reward, CPU-s
  double trained_cpu_s = 0;                      // the agents' training, mean per reward
  std::vector<std::string> predicted_order;      // the combined rule's order, best first
};

struct PredictiveScores {
  std::vector<ScoredLevel> columns;  // per speed, the paper agent's level, then the areas
};

PredictiveScores ScorePredictive(const PredictiveRaw& raw);

// results.json (the raw measurements, so `--rescore` can re-read them, and the scores)
// and results.md.
nlohmann::json PredictiveJson(const PredictiveRaw& raw, const PredictiveScores& scores);
std::string PredictiveMarkdown(const PredictiveRaw& raw, const PredictiveScores& scores);
// The raw measurements and args back from results.json.
Result<PredictiveRaw> PredictiveRawFromJson(const nlohmann::json& j);

// One scatter plot per column: the combined rule's predicted rank against the agents'.
struct PredictivePlot {
  std::string name;  // file name, "scatter_10.svg", "scatter_areas.svg"
  std::string svg;
};
Result<std::vector<PredictivePlot>> PredictivePlots(const PredictiveScores& scores,
                                                    const std::vector<std::string>& names);

}  // namespace ra::experiments
