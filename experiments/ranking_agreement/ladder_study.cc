#include "experiments/ranking_agreement/ladder_study.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <memory>

#include <fmt/format.h>

#include "common/cpu_time.h"
#include "common/rng.h"
#include "common/stats.h"
#include "dqn/dqn_policy.h"
#include "experiments/ranking_agreement/agents.h"

namespace ra::experiments {

Status ValidateLadderStudy(const LadderStudyArgs& a) {
  if (a.train_seeds < 2 || a.train_seeds > 20 || a.tracks < 2 || a.tracks > 10000 || a.bootstrap < 100 ||
      a.dqn_checkpoints.size() < 2) {
    return FieldError("", "need 2..20 training seeds, 2..10000 tracks, >= 100 bootstrap resamples and "
                          ">= 2 DQN checkpoints");
  }
  for (std::size_t i = 0; i < a.dqn_checkpoints.size(); ++i) {
    if (a.dqn_checkpoints[i] < 1000 || (i > 0 && a.dqn_checkpoints[i] <= a.dqn_checkpoints[i - 1])) {
      return FieldError("dqn_checkpoints", "--dqn-checkpoints must be increasing training budgets >= 1000 steps");
    }
  }
  return {};
}

Draw Identity(int n) {
  Draw d(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) d[static_cast<std::size_t>(i)] = i;
  return d;
}

void LevelMeans(const LevelScores& x, const Draw& agents, const Draw& tracks, double max_steps,
                std::vector<double>& steps, std::vector<double>& abs_d) {
  steps.assign(x.steps.size(), 0.0);
  abs_d.assign(x.steps.size(), 0.0);
  for (std::size_t r = 0; r < x.steps.size(); ++r) {
    const std::size_t n_agents = x.steps[r].size();
    double s = 0, d = 0;
    int count = 0;
    for (int a : agents) {
      const auto ai = static_cast<std::size_t>(a) % n_agents;  // MCTS has one agent
      for (int t : tracks) {
        s += x.steps[r][ai][static_cast<std::size_t>(t)];
        d += x.abs_d[r][ai][static_cast<std::size_t>(t)];
        ++count;
      }
    }
    steps[r] = s / count / max_steps;
    abs_d[r] = d / count;
  }
}

namespace {

Draw Resample(int n, Rng& rng) {
  Draw d(static_cast<std::size_t>(n));
  for (int& i : d) i = static_cast<int>(rng.Below(static_cast<std::uint32_t>(n)));
  return d;
}

// A side's per-reward score over several levels: the area under mean normalised steps
// (levels equally spaced) and mean |d| over the levels, as the ladder orders them.
SideScores AreaScores(const std::vector<LevelScores>& levels, const Draw& agents, const Draw& tracks,
                      double max_steps) {
  SideScores out;
  std::vector<std::vector<double>> means, ds;
  for (const LevelScores& l : levels) {
    std::vector<double> s, d;
    LevelMeans(l, agents, tracks, max_steps, s, d);
    means.push_back(s);
    ds.push_back(d);
  }
  const std::size_t n = levels.front().steps.size();
  for (std::size_t r = 0; r < n; ++r) {
    double area = 0, d = 0;
    for (std::size_t l = 0; l + 1 < means.size(); ++l) area += 0.5 * (means[l][r] + means[l + 1][r]);
    for (const auto& dl : ds) d += dl[r];
    out.mean_steps.push_back(area / static_cast<double>(means.size() - 1));
    out.mean_abs_d.push_back(d / static_cast<double>(ds.size()));
  }
  return out;
}

SideScores OneLevel(const LevelScores& l, const Draw& agents, const Draw& tracks, double max_steps) {
  SideScores out;
  LevelMeans(l, agents, tracks, max_steps, out.mean_steps, out.mean_abs_d);
  return out;
}

// τ on the strict orders, with a bootstrap over tracks and training seeds: `score`
// gives both sides' scores for one draw (MCTS ignores the seed draw).
TauCi BootstrapTau(const std::vector<std::string>& names, int tracks, int seeds, int resamples, std::uint64_t seed,
                   const std::function<std::pair<SideScores, SideScores>(const Draw&, const Draw&)>& score) {
  TauCi out;
  const auto [m, d] = score(Identity(seeds), Identity(tracks));
  out.point = Compare(names, m, d);
  Rng rng(seed);
  std::vector<double> taus;
  for (int b = 0; b < resamples; ++b) {
    const Draw sd = Resample(seeds, rng), tr = Resample(tracks, rng);
    const auto [mb, db] = score(sd, tr);
    const double tau = Compare(names, mb, db).orders.tau_b;
    if (std::isfinite(tau)) taus.push_back(tau);
  }
  out.defined = static_cast<int>(taus.size());
  if (!taus.empty()) {
    out.lo = Percentile(taus, 0.025);
    out.hi = Percentile(taus, 0.975);
  }
  return out;
}

// MCTS episodes of a ladder (full grid) as LevelScores per listed level.
std::vector<LevelScores> MctsLevels(const mcts::LadderReport& ladder, const std::vector<std::string>& names) {
  std::vector<LevelScores> out;
  for (const auto& level : ladder.levels) {
    LevelScores l;
    for (const std::string& name : names) {
      for (const mcts::RankedRow& row : level->ranking) {
        if (row.stats.name != name) continue;
        l.steps.push_back({row.stats.steps});
        l.abs_d.push_back({row.stats.abs_d});
      }
    }
    out.push_back(std::move(l));
  }
  return out;
}

// The ranking configuration both ladders start from (full grid, no references).
mcts::RankConfig BaseRankConfig(const LadderStudyArgs& a) {
  mcts::RankConfig rc;
  rc.env.max_steps = a.max_steps;
  rc.seed0 = a.seed0;
  rc.tracks = a.tracks;
  rc.threads = a.threads;
  rc.mcts.iterations = a.iterations;
  rc.references = false;
  return rc;
}

// The speed ladder and the budget ladder with one rollout policy, full grid (no early
// stop: the agreement needs every level of every reward).
Result<MctsSide> RunMctsSide(const LadderStudyArgs& a, const std::vector<mcts::Candidate>& candidates,
                             const std::vector<std::string>& names, mcts::RolloutPolicy rollout,
                             const ProgressFor& progress) {
  mcts::RankConfig rc = BaseRankConfig(a);
  rc.mcts.rollout = rollout;
  const std::string name(mcts::RolloutName(rollout));
  const auto rank = [&](mcts::LadderConfig ladder, double speed, const std::string& what) {
    mcts::RankConfig c = rc;
    c.env.speed = speed;
    ladder.early_stop = false;
    c.ladder = ladder;
    RunControl control;
    control.on_progress = Progress(progress, "MCTS (" + name + " rollouts) " + what);
    return mcts::Rank(candidates, c, control);
  };
  MctsSide side;
  side.rollout = name;
  double cpu0 = ProcessCpuSeconds();
  auto speed_rank = rank(a.speed_ladder, rc.env.speed, "speed ladder");
  side.speed_cpu_s = ProcessCpuSeconds() - cpu0;
  cpu0 = ProcessCpuSeconds();
  auto budget_rank = rank(a.budget_ladder, a.budget_speed, "budget ladder");
  side.budget_cpu_s = ProcessCpuSeconds() - cpu0;
  if (!speed_rank) return std::unexpected(speed_rank.error());
  if (!budget_rank) return std::unexpected(budget_rank.error());
  if (!speed_rank->failed.empty() || !budget_rank->failed.empty()) {
    return MakeError(ErrorKind::kInternal, "non_finite_reward", "a reward is not finite (rank it for details)");
  }
  side.speed = MctsLevels(*speed_rank->ladder, names);
  side.budget = MctsLevels(*budget_rank->ladder, names);
  side.speed_ladder = speed_rank->ladder;
  side.budget_ladder = budget_rank->ladder;
  side.one_ranking_cpu_s = speed_rank->ladder->levels[0]->candidate_cpu_s;
  return side;
}

struct DqnLevel {
  LevelScores scores;
  double train_cpu_s = 0, eval_cpu_s = 0;
  std::int64_t train_steps = 0;
};

// Trains every reward × seed at `env` with `steps` and evaluates greedily on the plan.
Result<DqnLevel> TrainAndEvaluate(const LadderStudyArgs& a, const std::vector<StudyReward>& specs,
                                  const sim::EnvConfig& env, std::int64_t steps, const std::string& label,
                                  const ProgressFor& progress) {
  dqn::DqnConfig base;
  base.env = env;
  base.steps = steps;
  base.frame_stack = a.frame_stack;
  auto variant = VariantByName(a.variant, base);
  if (!variant) return std::unexpected(variant.error());
  DqnLevel out;
  double cpu0 = ProcessCpuSeconds();
  Result<VariantAgents> agents = MakeError(ErrorKind::kInternal, "not_run", "not run");
  agents = TrainVariant(*variant, specs, a.train_seeds, a.threads,
                        Progress(progress, fmt::format("DQN {}: training {} agents", label,
                                                       specs.size() * static_cast<std::size_t>(a.train_seeds))));
  if (!agents) return std::unexpected(agents.error());
  out.train_cpu_s = ProcessCpuSeconds() - cpu0;
  for (const auto& t : agents->agents) out.train_steps += t.env_steps;
  cpu0 = ProcessCpuSeconds();
  sim::EvaluationPlan plan{env, a.seed0, a.tracks, a.threads};
  const auto n_seeds = static_cast<std::size_t>(a.train_seeds);
  for (std::size_t r = 0; r < specs.size(); ++r) {
    out.scores.steps.emplace_back();
    out.scores.abs_d.emplace_back();
    for (std::size_t s = 0; s < n_seeds; ++s) {
      auto net = std::make_shared<const dqn::Mlp>(agents->agents[r * n_seeds + s].network);
      auto stats = dqn::Evaluate(net, specs[r].name, specs[r].reward, plan);
      if (!stats) return std::unexpected(stats.error());
      out.scores.steps.back().push_back(stats->steps);
      out.scores.abs_d.back().push_back(stats->abs_d);
    }
  }
  out.eval_cpu_s = ProcessCpuSeconds() - cpu0;
  return out;
}

// DQN agents trained at every speed level, and at the budget speed with every training
// budget (the speed ladder's agents are reused where they match).
Status RunDqnSide(const LadderStudyArgs& a, const std::vector<StudyReward>& rewards, const ProgressFor& progress,
                  LadderStudy& out) {
  const sim::EnvConfig base_env = BaseRankConfig(a).env;
  // Trains and evaluates one DQN level into `levels`, adding its cost to the totals.
  const auto run_level = [&](double speed, std::int64_t steps, const std::string& label,
                             std::vector<LevelScores>& levels) -> Status {
    sim::EnvConfig env = base_env;
    env.speed = speed;
    RA_ASSIGN_OR_RETURN(DqnLevel level, TrainAndEvaluate(a, rewards, env, steps, label, progress));
    out.train_cpu_s += level.train_cpu_s;
    out.eval_cpu_s += level.eval_cpu_s;
    out.train_steps += level.train_steps;
    out.level_train_cpu_s.push_back(level.train_cpu_s);
    levels.push_back(std::move(level.scores));
    return {};
  };
  for (double speed : a.speed_ladder.levels) {
    RA_TRY(run_level(speed, a.dqn_steps, fmt::format("{:g} m/s", speed), out.dqn_speed));
  }
  for (std::int64_t budget : a.dqn_checkpoints) {
    const auto& levels = a.speed_ladder.levels;
    const auto same = std::find(levels.begin(), levels.end(), a.budget_speed);
    if (budget == a.dqn_steps && same != levels.end()) {
      out.dqn_budget.push_back(out.dqn_speed[static_cast<std::size_t>(same - levels.begin())]);
      continue;
    }
    RA_TRY(run_level(a.budget_speed, budget, fmt::format("{} steps", budget), out.dqn_budget));
  }
  return {};
}

// Agreement with bootstrap CIs over tracks and training seeds, for one rollout policy.
void Agree(const LadderStudyArgs& a, const LadderStudy& study, MctsSide& side) {
  const std::vector<std::string>& names = study.names;
  const double max_steps = a.max_steps;
  const int n_levels = static_cast<int>(a.speed_ladder.levels.size());
  for (int l = 0; l < n_levels; ++l) {
    side.per_level.push_back(BootstrapTau(names, a.tracks, a.train_seeds, a.bootstrap, MixSeed(a.seed0, 100 + l),
                                          [&](const Draw& sd, const Draw& tr) {
                                            return std::make_pair(OneLevel(side.speed[l], sd, tr, max_steps),
                                                                  OneLevel(study.dqn_speed[l], sd, tr, max_steps));
                                          }));
  }
  side.areas = BootstrapTau(names, a.tracks, a.train_seeds, a.bootstrap, MixSeed(a.seed0, 200),
                            [&](const Draw& sd, const Draw& tr) {
                              return std::make_pair(AreaScores(side.speed, sd, tr, max_steps),
                                                    AreaScores(study.dqn_speed, sd, tr, max_steps));
                            });
  side.budget_tau = BootstrapTau(names, a.tracks, a.train_seeds, a.bootstrap, MixSeed(a.seed0, 300),
                                 [&](const Draw& sd, const Draw& tr) {
                                   return std::make_pair(AreaScores(side.budget, sd, tr, max_steps),
                                                         AreaScores(study.dqn_budget, sd, tr, max_steps));
                                 });
}

}  // namespace

Result<LadderStudy> RunLadderStudy(const LadderStudyArgs& a, const std::vector<StudyReward>& rewards,
                                   const ProgressFor& progress) {
  RA_TRY(ValidateLadderStudy(a));
  LadderStudy out;
  out.args = a;
  std::vector<mcts::Candidate> candidates;
  for (const StudyReward& s : rewards) {
    out.names.push_back(s.name);
    candidates.push_back({s.name, s.reward});
  }
  const double cpu_start = ProcessCpuSeconds();
  for (mcts::RolloutPolicy rollout : a.rollouts) {
    RA_ASSIGN_OR_RETURN(MctsSide side, RunMctsSide(a, candidates, out.names, rollout, progress));
    out.sides.push_back(std::move(side));
  }
  out.mcts = BaseRankConfig(a).mcts;
  out.mcts.rollout = a.rollouts.front();
  RA_TRY(RunDqnSide(a, rewards, progress, out));
  for (MctsSide& side : out.sides) Agree(a, out, side);
  out.total_cpu_s = ProcessCpuSeconds() - cpu_start;
  return out;
}

}  // namespace ra::experiments
