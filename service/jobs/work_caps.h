// Work caps at submission (issue 12). Single fields have caps (JobLimits), but their
// product is what a job costs: 16 rewards × 1000 tracks × 20 000 iterations passes every
// single cap and would run for years. Each kind estimates its total work from its config
// — simulator steps, DQN arithmetic, memory for tracks and replay — and refuses it with
// 422 "over_limit" naming the fields and the cap (a server flag). Environment configs are
// also checked for physical sense before anything is allocated from them: a
// `sample_spacing` of 1e-9 m asks the track generator for 10^10 points.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "common/error.h"
#include "service/service_config.h"
#include "sim/env_config.h"

namespace ra::mcts {
struct RankConfig;
}
namespace ra::dqn {
struct DqnConfig;
}
namespace ra::experiments {
struct LadderStudyArgs;
struct PredictiveArgs;
}

namespace ra::service {

// 422 "over_limit" naming `field`, with a message that says what the estimate was.
std::unexpected<Error> OverLimit(std::string field, std::string message);

// Physical ranges and the track's memory; `prefix` names the config ("env", "dqn.env").
Status CheckEnvSense(const sim::EnvConfig& env, const std::string& prefix, const JobLimits& limits);

// Centerline samples one track of `env` holds (what Track::Generate reserves).
double TrackPoints(const sim::EnvConfig& env);

// Simulator steps of ranking `candidates` rewards (plus the references) under `rank`.
double RankSimSteps(const mcts::RankConfig& rank, int candidates);
// `learnability_steps`: simulator steps of measuring the candidates' learnability, added
// once (not per repeat).
Status CheckRankWork(const mcts::RankConfig& rank, int candidates, const JobLimits& limits,
                     double repeats = 1, const std::string& repeats_field = "", double learnability_steps = 0);

// Multiply-adds of training and evaluating the network, and the replay buffer's bytes.
double DqnWork(const dqn::DqnConfig& dqn, int eval_tracks, int eval_max_steps);
Status CheckDqnWork(const dqn::DqnConfig& dqn, int eval_tracks, int eval_max_steps, const JobLimits& limits);

// Simulator steps of one ladder's ranking, summed over its levels (rank.ladder set).
double LadderSimSteps(const mcts::RankConfig& rank, int candidates);

// A study job (study_job.cc): the single-field caps, the MCTS ladders of every rollout
// policy within max_sim_steps, each agent within max_train_work, all agents together
// within max_study_work. Errors name `study.<field>`.
// `learnability_steps`: the rewards' learnability measurement ("learnability": true), counted
// with the ladders.
Status CheckStudyWork(const experiments::LadderStudyArgs& study, int rewards, const JobLimits& limits,
                      double learnability_steps = 0);

// A predictive-validity study job (predictive_work.cc): its estimated simulator steps —
// every reward's planner episodes and learnability measurement at every level — and the
// training steps of every agent (the probes are these trainings read early).
struct PredictiveWork {
  double planner_sim_steps = 0;
  double learnability_sim_steps = 0;
  double train_steps = 0;
};
Result<PredictiveWork> EstimatePredictiveWork(const experiments::PredictiveArgs& study, int rewards);
// The single-field caps, every level's environment, planner and learnability within
// max_sim_steps, each agent within max_train_work, all agents (their probes' evaluations
// included) within max_study_work. Errors name `study.<field>`.
Status CheckPredictiveWork(const experiments::PredictiveArgs& study, int rewards, const JobLimits& limits);

struct JobWork;

// The one admission path of every kind (job_work.h): the declared work against the caps.
// kInternal "undeclared_work" when a kind declared nothing and is not no_simulation.
Status AdmitWork(const JobWork& work, const JobLimits& limits, std::string_view kind);

// The caps, for GET /v1/limits.
nlohmann::json LimitsJson(const JobLimits& limits);

}  // namespace ra::service
