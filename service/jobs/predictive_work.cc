// The work caps of a predictive-validity study job (work_caps.h): the planner and the
// learnability measurement count against --max-sim-steps together, the agents and their
// probes against --max-train-work and --max-study-work.
#include <fmt/format.h>

#include "experiments/predictive_validity/predictive_study.h"
#include "learnability/learnability_config.h"
#include "mcts/rank.h"
#include "service/jobs/job_kind.h"
#include "service/jobs/work_caps.h"

namespace ra::service {
namespace {

// The ranking MeasurePlanner runs for one reward at one level.
mcts::RankConfig LevelRank(const experiments::PredictiveArgs& a, double speed) {
  mcts::RankConfig rc;
  rc.env.max_steps = a.max_steps;
  rc.env.speed = speed;
  rc.mcts = experiments::PinnedPlanner(a);
  rc.tracks = a.tracks;
  rc.references = false;
  return rc;
}

}  // namespace

Result<PredictiveWork> EstimatePredictiveWork(const experiments::PredictiveArgs& a, int rewards) {
  PredictiveWork w;
  for (double speed : a.speeds) {
    w.planner_sim_steps += RankSimSteps(LevelRank(a, speed), rewards);
    w.learnability_sim_steps +=
        rewards * learnability::LearnabilitySimSteps(a.learnability, a.iterations, a.depth, a.tracks);
  }
  RA_ASSIGN_OR_RETURN(auto units, experiments::PredictiveTrainingUnits(a, rewards));
  for (const auto& u : units) w.train_steps += static_cast<double>(u.config.steps);
  return w;
}

Status CheckPredictiveWork(const experiments::PredictiveArgs& a, int rewards, const JobLimits& limits) {
  RA_TRY(CapAt(a.tracks, limits.max_tracks, "study.tracks.count"));
  RA_TRY(CapAt(a.iterations, limits.max_iterations, "study.iterations"));
  RA_TRY(CapAt(a.depth, limits.max_rollout_depth, "study.depth"));
  RA_TRY(CapAt(a.max_steps, limits.max_episode_steps, "study.max_steps"));
  RA_TRY(CapAt(a.dqn_steps, limits.max_train_steps, "study.dqn_steps"));
  for (double speed : a.speeds) RA_TRY(CheckEnvSense(LevelRank(a, speed).env, "study.speeds", limits));
  RA_ASSIGN_OR_RETURN(PredictiveWork w, EstimatePredictiveWork(a, rewards));
  const double sim_steps = w.planner_sim_steps + w.learnability_sim_steps;
  if (sim_steps > limits.max_sim_steps) {
    return OverLimit("study.tracks.count",
                     fmt::format("the planner and the learnability measurement would take about {:.3g} simulator "
                                 "steps ({:.3g} planner, {:.3g} learnability; {} rewards × {} speeds × {} tracks), "
                                 "over this server's cap of {:.3g} (--max-sim-steps); lower tracks.count, "
                                 "iterations, depth, max_steps, the speeds or the learnability config",
                                 sim_steps, w.planner_sim_steps, w.learnability_sim_steps, rewards, a.speeds.size(),
                                 a.tracks, limits.max_sim_steps));
  }
  RA_ASSIGN_OR_RETURN(auto units, experiments::PredictiveTrainingUnits(a, rewards));
  double work = 0;
  for (const auto& u : units) {
    if (auto s = CheckDqnWork(u.config, a.tracks, a.max_steps, limits); !s) {
      Error e = s.error();
      e.field = "study.dqn_steps";
      e.message = "one agent: " + e.message;
      return std::unexpected(std::move(e));
    }
    // A probe is the same training evaluated once more, on the same tracks.
    const int evaluations = u.probe_at > 0 ? 2 : 1;
    work += DqnWork(u.config, evaluations * a.tracks, a.max_steps);
  }
  if (work <= limits.max_study_work) return {};
  return OverLimit("study.train_seeds",
                   fmt::format("the trainings and their probes would take about {:.3g} multiply-adds ({} agents: "
                               "{} rewards × {} train_seeds × {} speeds{}), over this server's cap of {:.3g} "
                               "(--max-study-work); lower train_seeds, dqn_steps or the speeds",
                               work, units.size(), rewards, a.train_seeds, a.speeds.size(),
                               a.paper_agent ? " and the paper-faithful agents" : "", limits.max_study_work));
}

}  // namespace ra::service
