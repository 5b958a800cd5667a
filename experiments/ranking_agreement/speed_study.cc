#include "experiments/ranking_agreement/speed_study.h"

#include <chrono>
#include <utility>

#include <fmt/format.h>

#include "baselines/reference_policies.h"
#include "common/check.h"
#include "common/parallel.h"

namespace ra::experiments {

Status ValidateSpeedStudy(const SpeedStudyArgs& a) {
  if (a.train_seeds < 1 || a.train_seeds > 20 || a.tracks < 2 || a.tracks > 10000 || a.speeds.empty() ||
      a.variants.empty()) {
    return FieldError("", "need 1..20 training seeds, 2..10000 tracks, a speed and a DQN variant");
  }
  const dqn::DqnConfig base = SpeedStudyDqnBase(a);
  for (const std::string& name : a.variants) {
    if (auto v = VariantByName(name, base); !v) return std::unexpected(v.error());
  }
  for (double speed : a.speeds) {
    sim::EnvConfig env = base.env;
    env.speed = speed;
    if (auto s = env.Validate(); !s) {
      Error e = s.error();
      e.message = "--speeds: " + e.message;
      return std::unexpected(std::move(e));
    }
  }
  return {};
}

dqn::DqnConfig SpeedStudyDqnBase(const SpeedStudyArgs& a) {
  dqn::DqnConfig base;
  base.steps = a.dqn_steps;
  base.frame_stack = a.frame_stack;
  base.env.max_steps = a.max_steps;
  return base;
}

namespace {

// The variants' agents on the plan's tracks: rows per variant, and their cost.
Status EvaluateAgents(const std::vector<VariantAgents>& variants, const std::vector<StudyReward>& rewards,
                      const sim::EvaluationPlan& plan, SpeedLevel& out) {
  for (const VariantAgents& v : variants) {
    auto rows = EvaluateVariant(v, rewards, plan);
    if (!rows) return std::unexpected(rows.error());
    for (const DqnRow& r : *rows) {
      out.dqn_eval_wall_s += r.wall_s;
      out.dqn_eval_sim_steps += r.sim_steps;
    }
    out.dqn.push_back(std::move(*rows));
  }
  return {};
}

// The MCTS ranking (references included) on the plan's tracks; its rows in reward order.
Status RankMcts(const SpeedStudyArgs& a, const std::vector<StudyReward>& rewards, const sim::EvaluationPlan& plan,
                const ProgressFor& progress, SpeedLevel& out) {
  mcts::RankConfig rc;
  rc.env = plan.env;
  rc.seed0 = a.seed0;
  rc.tracks = a.tracks;
  rc.threads = a.threads;
  rc.mcts.iterations = a.iterations;
  rc.mcts.decision_budget = mcts::DecisionBudget::kFixed;  // as its committed results (docs/mcts.md)
  std::vector<mcts::Candidate> candidates;
  for (const StudyReward& s : rewards) candidates.push_back({s.name, s.reward});
  Result<mcts::RankReport> report = MakeError(ErrorKind::kInternal, "not_run", "not run");
  {
    RunControl control;
    control.on_progress = Progress(progress, fmt::format("MCTS ranking at {} m/s", out.speed));
    report = mcts::Rank(candidates, rc, control, baselines::StandardReferences());
  }
  if (!report) return std::unexpected(report.error());
  out.mcts_wall_s = report->wall_s;
  out.mcts_sim_steps = report->sim_steps;
  out.references = report->references;
  for (const StudyReward& s : rewards) {
    const mcts::RankedRow* found = nullptr;
    for (const mcts::RankedRow& row : report->ranking) {
      if (row.stats.name == s.name) found = &row;
    }
    RA_CHECK(found != nullptr);
    out.mcts.push_back(*found);
  }
  return {};
}

Result<SpeedLevel> RunLevel(const SpeedStudyArgs& a, double speed, const std::vector<StudyReward>& rewards,
                            const std::vector<VariantAgents>& variants, const sim::EnvConfig& train_env,
                            const ProgressFor& progress) {
  sim::EvaluationPlan plan;
  plan.env = train_env;
  plan.env.speed = speed;
  plan.seed0 = a.seed0;
  plan.tracks = a.tracks;
  plan.threads = a.threads;
  if (auto v = plan.env.Validate(); !v) return std::unexpected(v.error());
  SpeedLevel out;
  out.speed = speed;
  RA_TRY(EvaluateAgents(variants, rewards, plan, out));
  RA_TRY(RankMcts(a, rewards, plan, progress, out));
  std::vector<std::string> names;
  SideScores mcts_scores;
  for (std::size_t r = 0; r < rewards.size(); ++r) {
    names.push_back(rewards[r].name);
    mcts_scores.mean_steps.push_back(out.mcts[r].stats.mean_steps);
    mcts_scores.mean_abs_d.push_back(out.mcts[r].stats.mean_abs_d);
  }
  for (const auto& rows : out.dqn) {
    SideScores s;
    for (const DqnRow& r : rows) {
      s.mean_steps.push_back(r.mean_steps);
      s.mean_abs_d.push_back(r.mean_abs_d);
    }
    out.comparisons.push_back(Compare(names, mcts_scores, s));
  }
  return out;
}

}  // namespace

Result<SpeedStudy> RunSpeedStudy(const SpeedStudyArgs& a, const std::vector<StudyReward>& rewards,
                                 const ProgressFor& progress) {
  RA_TRY(ValidateSpeedStudy(a));
  const auto t_start = std::chrono::steady_clock::now();
  SpeedStudy out;
  out.args = a;
  for (const StudyReward& r : rewards) {
    out.names.push_back(r.name);
    out.paths.push_back(r.path);
  }
  const dqn::DqnConfig base = SpeedStudyDqnBase(a);
  out.train_speed = base.env.speed;
  for (const std::string& name : a.variants) {
    RA_ASSIGN_OR_RETURN(DqnVariant v, VariantByName(name, base));
    const auto label = fmt::format("training {} agents ({})", rewards.size() * static_cast<std::size_t>(a.train_seeds),
                                   v.name);
    RA_ASSIGN_OR_RETURN(VariantAgents agents, TrainVariant(v, rewards, a.train_seeds, a.threads,
                                                           Progress(progress, label)));
    out.variants.push_back(std::move(agents));
  }
  for (double speed : a.speeds) {
    RA_ASSIGN_OR_RETURN(SpeedLevel level, RunLevel(a, speed, rewards, out.variants, base.env, progress));
    out.levels.push_back(std::move(level));
  }
  out.total_wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  out.threads = a.threads == 0 ? DefaultThreads() : a.threads;
  return out;
}

}  // namespace ra::experiments
