#include "experiments/predictive_validity/predictive_study.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <memory>

#include <fmt/format.h>

#include "common/stats.h"
#include "experiments/ranking_agreement/agents.h"
#include "experiments/ranking_agreement/training_tasks.h"
#include "learnability/learnability.h"
#include "mcts/rank.h"

namespace ra::experiments {
namespace {

constexpr std::int64_t kProbeGrain = 1000;  // the trainer's progress interval (training_tasks.h)

sim::EnvConfig LevelEnv(const PredictiveArgs& a, double speed) {
  sim::EnvConfig env;
  env.max_steps = a.max_steps;
  env.speed = speed;
  return env;
}

// The reward's planner episodes at one level: its own ranking, so its CPU time is its own.
Status MeasurePlanner(const PredictiveArgs& a, const StudyReward& reward, double speed,
                      const PredictiveExecutors& executors, RewardLevel& out) {
  mcts::RankConfig rc;
  rc.env = LevelEnv(a, speed);
  rc.mcts = PinnedPlanner(a);
  rc.seed0 = a.seed0;
  rc.tracks = a.tracks;
  rc.threads = a.threads;
  rc.references = false;
  RunControl control;
  control.cancel = executors.cancel;
  RA_ASSIGN_OR_RETURN(mcts::RankReport report,
                      mcts::Rank({{reward.name, reward.reward}}, rc, control, {}, executors.episodes));
  if (report.ranking.size() != 1) {
    return MakeError(ErrorKind::kInvalidArgument, "non_finite_reward",
                     reward.name + " is not finite under the planner (rank it for details)");
  }
  out.planner_steps = report.ranking.front().stats.mean_steps;
  out.planner_abs_d = report.ranking.front().stats.mean_abs_d;
  out.planner_cpu_s = report.candidate_cpu_s;
  return {};
}

Status MeasureLearnability(const PredictiveArgs& a, const StudyReward& reward, double speed, RewardLevel& out) {
  learnability::LearnabilityConfig config = a.learnability;
  config.threads = a.threads;
  RA_ASSIGN_OR_RETURN(auto l, learnability::Measure(reward.reward, LevelEnv(a, speed), PinnedPlanner(a), a.seed0,
                                                    a.tracks, config));
  out.effective_horizon = l.effective_horizon;
  out.greedy_fraction_1 = l.greedy_fraction.at(1);
  out.action_gap = l.action_gap;
  out.learnability_cpu_s = l.cpu_s;
  return {};
}

// Where a training unit's agent goes: every agent of the study trains in one batch
// (steering per level with its probe, then the paper-faithful agent).
struct Unit {
  std::size_t level = 0, reward = 0;
  bool paper = false;
};

Result<dqn::DqnConfig> AgentConfig(const PredictiveArgs& a, double speed, bool paper) {
  dqn::DqnConfig base;
  base.env = LevelEnv(a, speed);
  base.steps = a.dqn_steps;
  base.frame_stack = paper ? a.paper_frame_stack : 1;
  RA_ASSIGN_OR_RETURN(DqnVariant v, VariantByName(paper ? "spec" : "steering", base));
  return v.config;
}

// Every agent of the study and where its outcome goes, in training order.
Status BuildUnits(const PredictiveArgs& a, std::size_t rewards, std::vector<TrainingUnit>& units,
                  std::vector<Unit>& where) {
  const auto add = [&](std::size_t l, bool paper) -> Status {
    RA_ASSIGN_OR_RETURN(dqn::DqnConfig config, AgentConfig(a, a.speeds[l], paper));
    for (std::size_t r = 0; r < rewards; ++r) {
      for (int s = 0; s < a.train_seeds; ++s) {
        TrainingUnit u{static_cast<int>(r), config, a.seed0, a.tracks};
        u.config.seed = static_cast<std::uint64_t>(s);
        if (!paper) u.probe_at = ProbeStep(a);
        units.push_back(std::move(u));
        where.push_back({l, r, paper});
      }
    }
    return {};
  };
  for (std::size_t l = 0; l < a.speeds.size(); ++l) RA_TRY(add(l, false));
  if (a.paper_agent) {
    const auto paper = std::find(a.speeds.begin(), a.speeds.end(), a.paper_speed);
    RA_TRY(add(static_cast<std::size_t>(paper - a.speeds.begin()), true));
  }
  return {};
}

Status TrainAgents(const PredictiveArgs& a, const std::vector<StudyReward>& rewards, const ProgressFor& progress,
                   const PredictiveExecutors& executors, PredictiveRaw& raw) {
  std::vector<TrainingUnit> units;
  std::vector<Unit> where;
  RA_TRY(BuildUnits(a, rewards.size(), units, where));
  auto bar = Progress(progress, fmt::format("DQN: training {} agents", units.size()));
  std::atomic<int> done{0};
  const auto units_done = [&](int n) {
    const int now = done.fetch_add(n) + n;
    if (bar) bar(static_cast<double>(now) / static_cast<double>(units.size()));
  };
  RunControl control;
  control.cancel = executors.cancel;
  RA_ASSIGN_OR_RETURN(auto agents, executors.trainings
                                       ? executors.trainings(units, units_done)
                                       : RunTrainingUnitsHere(rewards, units, a.threads, units_done, control));
  if (agents.size() != units.size()) {
    return MakeError(ErrorKind::kInternal, "bad_trainings", "the executor returned a different number of agents");
  }
  for (std::size_t i = 0; i < units.size(); ++i) {
    const TrainedAgent& agent = agents[i];
    RewardLevel& rl = raw.levels[where[i].level][where[i].reward];
    if (where[i].paper) {
      rl.paper_steps.push_back(Mean(agent.steps));
      rl.paper_abs_d.push_back(Mean(agent.abs_d));
      rl.paper_train_cpu_s += agent.train_cpu_s;
      raw.total_cpu_s += agent.train_cpu_s + agent.eval_cpu_s;
      continue;
    }
    rl.dqn_steps.push_back(Mean(agent.steps));
    rl.dqn_abs_d.push_back(Mean(agent.abs_d));
    rl.probe_steps.push_back(Mean(agent.probe_steps));
    rl.probe_abs_d.push_back(Mean(agent.probe_abs_d));
    rl.train_cpu_s += agent.train_cpu_s;
    rl.probe_cpu_s += agent.probe_cpu_s;
    raw.total_cpu_s += agent.train_cpu_s + agent.eval_cpu_s;
  }
  return {};
}

// The agents of an earlier run, when it trained exactly what this run would.
Status CopyAgents(const PredictiveArgs& a, const PredictiveRaw& from, PredictiveRaw& raw) {
  const PredictiveArgs& f = from.args;
  if (from.names != raw.names || f.speeds != a.speeds || f.tracks != a.tracks || f.seed0 != a.seed0 ||
      f.dqn_steps != a.dqn_steps || f.train_seeds != a.train_seeds || f.probe_fraction != a.probe_fraction ||
      f.paper_agent != a.paper_agent || f.paper_speed != a.paper_speed ||
      f.paper_frame_stack != a.paper_frame_stack || f.max_steps != a.max_steps) {
    return FieldError("agents_from", "its rewards, levels, tracks or training config differ from this run's");
  }
  for (std::size_t l = 0; l < raw.levels.size(); ++l) {
    for (std::size_t r = 0; r < raw.names.size(); ++r) {
      const RewardLevel& x = from.levels[l][r];
      RewardLevel& y = raw.levels[l][r];
      y.dqn_steps = x.dqn_steps;
      y.dqn_abs_d = x.dqn_abs_d;
      y.probe_steps = x.probe_steps;
      y.probe_abs_d = x.probe_abs_d;
      y.train_cpu_s = x.train_cpu_s;
      y.probe_cpu_s = x.probe_cpu_s;
      y.paper_steps = x.paper_steps;
      y.paper_abs_d = x.paper_abs_d;
      y.paper_train_cpu_s = x.paper_train_cpu_s;
    }
  }
  return {};
}

}  // namespace

Status ValidatePredictive(const PredictiveArgs& a) {
  if (a.specs.size() < 2) return FieldError("specs", "the study needs at least two rewards");
  if (a.speeds.size() < 2) return FieldError("speeds", "the areas need at least two levels");
  if (!std::is_sorted(a.speeds.begin(), a.speeds.end())) return FieldError("speeds", "levels must increase");
  if (a.tracks < 1 || a.tracks > 1000) return FieldError("tracks", "must be in [1, 1000]");
  if (a.train_seeds < 1 || a.train_seeds > 20) return FieldError("train_seeds", "must be in [1, 20]");
  if (a.dqn_steps < 2 * kProbeGrain) return FieldError("dqn_steps", "must be at least 2000 (the probe needs 1000)");
  if (!(a.probe_fraction > 0 && a.probe_fraction < 1)) return FieldError("probe_fraction", "must be in (0, 1)");
  if (a.paper_agent && std::find(a.speeds.begin(), a.speeds.end(), a.paper_speed) == a.speeds.end()) {
    return FieldError("paper_speed", "must be one of the speeds");
  }
  if (a.bootstrap < 100 || a.bootstrap > 100000) return FieldError("bootstrap", "must be in [100, 100000]");
  RA_TRY(PinnedPlanner(a).Validate());
  RA_TRY(a.learnability.Validate());
  for (double speed : a.speeds) {
    RA_TRY(AgentConfig(a, speed, false));
    if (a.paper_agent && speed == a.paper_speed) RA_TRY(AgentConfig(a, speed, true));
  }
  return {};
}

mcts::MctsConfig PinnedPlanner(const PredictiveArgs& a) {
  mcts::MctsConfig m;
  m.iterations = a.iterations;
  m.c = 0.7071;
  m.depth = a.depth;
  m.gamma = a.gamma;
  m.seed = 0;
  m.normalize = true;
  m.budget = mcts::BudgetKind::kIterations;
  m.reuse = false;
  m.rollout = a.rollout;
  m.decision_budget = mcts::DecisionBudget::kFixed;
  return m;
}

std::int64_t ProbeStep(const PredictiveArgs& a) {
  const auto raw = static_cast<std::int64_t>(a.probe_fraction * static_cast<double>(a.dqn_steps));
  return std::max(kProbeGrain, raw / kProbeGrain * kProbeGrain);
}

Result<std::vector<TrainingUnit>> PredictiveTrainingUnits(const PredictiveArgs& a, int rewards) {
  std::vector<TrainingUnit> units;
  std::vector<Unit> where;
  RA_TRY(BuildUnits(a, static_cast<std::size_t>(rewards), units, where));
  return units;
}

Result<PredictiveRaw> RunPredictiveStudy(const PredictiveArgs& a, const std::vector<StudyReward>& rewards,
                                         const ProgressFor& progress, const PredictiveRaw* agents,
                                         const PredictiveExecutors& executors) {
  RA_TRY(ValidatePredictive(a));
  PredictiveRaw raw;
  raw.args = a;
  for (const StudyReward& r : rewards) raw.names.push_back(r.name);
  raw.levels.assign(a.speeds.size(), std::vector<RewardLevel>(rewards.size()));
  auto bar = Progress(progress, "planner and learnability");
  for (std::size_t l = 0; l < a.speeds.size(); ++l) {
    for (std::size_t r = 0; r < rewards.size(); ++r) {
      RewardLevel& rl = raw.levels[l][r];
      RA_TRY(MeasurePlanner(a, rewards[r], a.speeds[l], executors, rl));
      // The measurement runs here, not as tasks: stop between rewards when cancelled.
      if (executors.cancel != nullptr && executors.cancel->load()) {
        return MakeError(ErrorKind::kCancelled, "cancelled", "cancelled");
      }
      RA_TRY(MeasureLearnability(a, rewards[r], a.speeds[l], rl));
      raw.total_cpu_s += rl.planner_cpu_s + rl.learnability_cpu_s;
      if (bar) bar(static_cast<double>(l * rewards.size() + r + 1) / static_cast<double>(a.speeds.size() * rewards.size()));
    }
  }
  bar = {};
  if (agents != nullptr) {
    RA_TRY(CopyAgents(a, *agents, raw));
  } else {
    RA_TRY(TrainAgents(a, rewards, progress, executors, raw));
  }
  return raw;
}

}  // namespace ra::experiments
