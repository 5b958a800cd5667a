// The ladder study's DQN side as units of work that can run anywhere (one process's
// threads, or tasks claimed by workers on other hosts): one agent is one reward trained
// with one seed at one level (speed, budget) and evaluated greedily on the level's
// tracks. Training and evaluation are deterministic in (config, reward), so whoever runs
// a unit and in whatever order, the study merged from the outcomes is the same.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "common/error.h"
#include "common/run_control.h"
#include "dqn/dqn_config.h"
#include "experiments/ranking_agreement/study.h"

namespace ra::experiments {

struct TrainingUnit {
  int reward = 0;          // index into the study's rewards
  dqn::DqnConfig config;   // the variant at the level: env, steps and the training seed set
  std::uint64_t eval_seed0 = 0;
  int eval_tracks = 0;
  // > 0: the same training is also evaluated greedily after this many steps, on the same
  // tracks (the short training probe of the predictive-validity study); a multiple of
  // 1000, the trainer's progress interval, so the probe's CPU time is read at that step.
  std::int64_t probe_at = 0;
};

struct TrainedAgent {
  std::vector<double> steps, abs_d;  // per evaluation track
  std::int64_t env_steps = 0;        // training steps taken
  double train_cpu_s = 0, eval_cpu_s = 0;  // thread CPU time
  // With TrainingUnit::probe_at: the network at that step, per evaluation track, and the
  // thread CPU time of training up to it plus its evaluation (train_cpu_s includes it).
  std::vector<double> probe_steps, probe_abs_d;
  double probe_cpu_s = 0;
};

// Runs every unit and returns the outcomes in the units' order; `units_done(n)` reports
// progress as units finish (thread-safe). Fails with kCancelled or a unit's error.
using TrainingExecutor = std::function<Result<std::vector<TrainedAgent>>(
    const std::vector<TrainingUnit>& units, const std::function<void(int)>& units_done)>;

// One unit on this thread (evaluation on one thread too: units run side by side).
Result<TrainedAgent> RunTrainingUnit(const StudyReward& reward, const TrainingUnit& unit,
                                     const RunControl& control = {});

// Every unit on `threads` threads here (0 = all cores).
Result<std::vector<TrainedAgent>> RunTrainingUnitsHere(const std::vector<StudyReward>& rewards,
                                                       const std::vector<TrainingUnit>& units, int threads,
                                                       const std::function<void(int)>& units_done,
                                                       const RunControl& control = {});

// Wire forms (doubles round-trip exactly). A unit names its reward, which the receiver
// resolves against its own copy of the study's rewards.
nlohmann::json ToJson(const TrainingUnit& unit, const std::string& reward_name);
struct NamedTrainingUnit {
  std::string reward_name;
  TrainingUnit unit;  // unit.reward unset (0): the receiver resolves the name
};
Result<NamedTrainingUnit> TrainingUnitFromJson(const nlohmann::json& j);
nlohmann::json ToJson(const TrainedAgent& agent);
Result<TrainedAgent> TrainedAgentFromJson(const nlohmann::json& j);

}  // namespace ra::experiments
