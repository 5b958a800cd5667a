// What both studies a `study` job runs (the ladder study and the predictive-validity one,
// study_job.cc) share: their phase bars as one job progress, and their agents' trainings
// as tasks over workers.
#pragma once

#include <string>
#include <vector>

#include "common/run_control.h"
#include "experiments/ranking_agreement/study.h"
#include "experiments/ranking_agreement/training_tasks.h"
#include "service/jobs/job_kind.h"

namespace ra::service {

// The study's phase bars, opened in the order of `weights` (each phase's estimated work),
// as one job progress: phase k's fraction f is (w_0 + … + w_{k−1} + f·w_k) / Σw.
experiments::ProgressFor JobProgress(const RunControl& control, std::vector<double> weights);

// Every agent's training as one task: {"task": "training", "reward", "dqn", "eval_tracks"}.
experiments::TrainingExecutor TrainingTaskExecutor(TaskRunner& tasks, const std::vector<std::string>& names);

// One such task, on this worker: the reward of that name in the job's config.
Result<nlohmann::json> RunTrainingTask(const JobContext& ctx, const nlohmann::json& spec);

}  // namespace ra::service
