#include "experiments/ranking_agreement/ladder_study.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <functional>
#include <memory>

#include <fmt/format.h>

#include "common/rng.h"
#include "common/stats.h"
#include "experiments/ranking_agreement/agents.h"
#include "experiments/ranking_agreement/training_tasks.h"

namespace ra::experiments {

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

// The speed ladder and the budget ladder with one rollout policy, full grid (no early
// stop: the agreement needs every level of every reward).
Result<MctsSide> RunMctsSide(const LadderStudyArgs& a, const std::vector<mcts::Candidate>& candidates,
                             const std::vector<std::string>& names, mcts::RolloutPolicy rollout,
                             const LadderStudyExecutors& executors, const ProgressFor& progress) {
  const std::string name(mcts::RolloutName(rollout));
  const auto rank = [&](bool budget, const std::string& what) {
    RunControl control;
    control.on_progress = Progress(progress, "MCTS (" + name + " rollouts) " + what);
    control.cancel = executors.cancel;
    return mcts::Rank(candidates, StudyRankConfig(a, rollout, budget), control, {}, executors.episodes);
  };
  MctsSide side;
  side.rollout = name;
  auto speed_rank = rank(false, "speed ladder");
  auto budget_rank = rank(true, "budget ladder");
  if (!speed_rank) return std::unexpected(speed_rank.error());
  if (!budget_rank) return std::unexpected(budget_rank.error());
  if (!speed_rank->failed.empty() || !budget_rank->failed.empty()) {
    return MakeError(ErrorKind::kInternal, "non_finite_reward", "a reward is not finite (rank it for details)");
  }
  // The episodes' own CPU time, wherever they ran (other workers' included).
  side.speed_cpu_s = speed_rank->candidate_cpu_s;
  side.budget_cpu_s = budget_rank->candidate_cpu_s;
  side.speed = MctsLevels(*speed_rank->ladder, names);
  side.budget = MctsLevels(*budget_rank->ladder, names);
  side.speed_ladder = speed_rank->ladder;
  side.budget_ladder = budget_rank->ladder;
  side.one_ranking_cpu_s = speed_rank->ladder->levels[0]->candidate_cpu_s;
  side.speed_report = std::make_shared<const mcts::RankReport>(std::move(*speed_rank));
  return side;
}

// Trains and evaluates every level's agents in one batch (so that, as tasks, every
// training of the study can run at once) and puts each level's scores where it goes.
// Each level's scores go to `into[level]`.
Status TrainAndEvaluate(const LadderStudyArgs& a, const std::vector<StudyReward>& specs,
                        const std::vector<StudyDqnLevel>& levels, const std::vector<std::vector<LevelScores>*>& into,
                        const LadderStudyExecutors& executors, const ProgressFor& progress, LadderStudy& out) {
  const auto n_seeds = static_cast<std::size_t>(a.train_seeds);
  std::vector<TrainingUnit> units;
  for (const StudyDqnLevel& level : levels) {
    for (std::size_t r = 0; r < specs.size(); ++r) {
      for (std::size_t s = 0; s < n_seeds; ++s) {
        TrainingUnit u{static_cast<int>(r), level.config, a.seed0, a.tracks};
        u.config.seed = s;
        units.push_back(std::move(u));
      }
    }
  }
  std::string label = levels.front().label;
  if (levels.size() > 1) label += " … " + levels.back().label;
  auto bar = Progress(progress, fmt::format("DQN {}: training {} agents", label, units.size()));
  std::atomic<int> done{0};
  const auto units_done = [&](int n) {
    const int now = done.fetch_add(n) + n;
    if (bar) bar(static_cast<double>(now) / static_cast<double>(units.size()));
  };
  // Longest trainings first (tasks are claimed in order): the batch then ends with short
  // ones, so no worker idles long beside the last one. Outcomes are put back in unit order.
  std::vector<std::size_t> order(units.size());
  for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t x, std::size_t y) { return units[x].config.steps > units[y].config.steps; });
  std::vector<TrainingUnit> longest_first;
  for (std::size_t k : order) longest_first.push_back(units[k]);
  RunControl control;
  control.cancel = executors.cancel;
  RA_ASSIGN_OR_RETURN(auto sorted_agents,
                      executors.trainings ? executors.trainings(longest_first, units_done)
                                          : RunTrainingUnitsHere(specs, longest_first, a.threads, units_done, control));
  if (sorted_agents.size() != units.size()) {
    return MakeError(ErrorKind::kInternal, "bad_trainings", "the executor returned a different number of agents");
  }
  std::vector<TrainedAgent> agents(units.size());
  for (std::size_t k = 0; k < order.size(); ++k) agents[order[k]] = std::move(sorted_agents[k]);
  std::size_t i = 0;
  for (std::size_t l = 0; l < levels.size(); ++l) {
    LevelScores scores;
    double level_train_cpu_s = 0;
    for (std::size_t r = 0; r < specs.size(); ++r) {
      scores.steps.emplace_back();
      scores.abs_d.emplace_back();
      for (std::size_t s = 0; s < n_seeds; ++s, ++i) {
        const TrainedAgent& agent = agents[i];
        if (static_cast<int>(agent.steps.size()) != a.tracks) {
          return MakeError(ErrorKind::kInternal, "bad_trainings", "an agent was evaluated on the wrong tracks");
        }
        scores.steps.back().push_back(agent.steps);
        scores.abs_d.back().push_back(agent.abs_d);
        level_train_cpu_s += agent.train_cpu_s;
        out.eval_cpu_s += agent.eval_cpu_s;
        out.train_steps += agent.env_steps;
      }
    }
    out.train_cpu_s += level_train_cpu_s;
    out.level_train_cpu_s.push_back(level_train_cpu_s);
    into[l]->push_back(std::move(scores));
  }
  return {};
}

// DQN agents trained at every speed level, and at the budget speed with every training
// budget (the speed ladder's agents are reused where they match).
Status RunDqnSide(const LadderStudyArgs& a, const std::vector<StudyReward>& rewards,
                  const LadderStudyExecutors& executors, const ProgressFor& progress, LadderStudy& out) {
  RA_ASSIGN_OR_RETURN(auto levels, StudyDqnLevels(a));
  std::vector<LevelScores> trained_budget;
  std::vector<std::vector<LevelScores>*> into;
  for (const StudyDqnLevel& level : levels) into.push_back(level.budget < 0 ? &out.dqn_speed : &trained_budget);
  RA_TRY(TrainAndEvaluate(a, rewards, levels, into, executors, progress, out));
  const auto& speeds = a.speed_ladder.levels;
  const auto same = std::find(speeds.begin(), speeds.end(), a.budget_speed);
  std::size_t next = 0;
  for (std::int64_t budget : a.dqn_checkpoints) {
    if (budget == a.dqn_steps && same != speeds.end()) {
      out.dqn_budget.push_back(out.dqn_speed[static_cast<std::size_t>(same - speeds.begin())]);
    } else {
      out.dqn_budget.push_back(std::move(trained_budget[next++]));
    }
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

mcts::RankConfig StudyRankConfig(const LadderStudyArgs& a, mcts::RolloutPolicy rollout, bool budget_ladder) {
  mcts::RankConfig rc;
  rc.env.max_steps = a.max_steps;
  rc.seed0 = a.seed0;
  rc.tracks = a.tracks;
  rc.threads = a.threads;
  rc.mcts.iterations = a.iterations;
  // The study's committed results were planned with K every decision, and its budget
  // ladder asks what K buys: the fixed budget, not the default (docs/mcts.md).
  rc.mcts.decision_budget = mcts::DecisionBudget::kFixed;
  rc.mcts.rollout = rollout;
  rc.references = false;
  mcts::LadderConfig ladder = budget_ladder ? a.budget_ladder : a.speed_ladder;
  ladder.early_stop = false;
  if (budget_ladder) rc.env.speed = a.budget_speed;
  rc.ladder = ladder;
  return rc;
}

Result<std::vector<StudyDqnLevel>> StudyDqnLevels(const LadderStudyArgs& a) {
  sim::EnvConfig base_env;
  base_env.max_steps = a.max_steps;
  std::vector<StudyDqnLevel> out;
  const auto add = [&](double speed, std::int64_t steps, std::int64_t budget, std::string label) -> Status {
    dqn::DqnConfig base;
    base.env = base_env;
    base.env.speed = speed;
    base.steps = steps;
    base.frame_stack = a.frame_stack;
    RA_ASSIGN_OR_RETURN(DqnVariant variant, VariantByName(a.variant, base));
    out.push_back({variant.config, budget, std::move(label)});
    return {};
  };
  for (double speed : a.speed_ladder.levels) RA_TRY(add(speed, a.dqn_steps, -1, fmt::format("{:g} m/s", speed)));
  const auto& speeds = a.speed_ladder.levels;
  const bool reuse = std::find(speeds.begin(), speeds.end(), a.budget_speed) != speeds.end();
  for (std::int64_t budget : a.dqn_checkpoints) {
    if (budget == a.dqn_steps && reuse) continue;
    RA_TRY(add(a.budget_speed, budget, budget, fmt::format("{} steps", budget)));
  }
  return out;
}

Result<LadderStudy> RunLadderStudy(const LadderStudyArgs& a, const std::vector<StudyReward>& rewards,
                                   const ProgressFor& progress, const LadderStudyExecutors& executors) {
  RA_TRY(ValidateLadderStudy(a));
  LadderStudy out;
  out.args = a;
  std::vector<mcts::Candidate> candidates;
  for (const StudyReward& s : rewards) {
    out.names.push_back(s.name);
    candidates.push_back({s.name, s.reward});
  }
  for (mcts::RolloutPolicy rollout : a.rollouts) {
    RA_ASSIGN_OR_RETURN(MctsSide side, RunMctsSide(a, candidates, out.names, rollout, executors, progress));
    out.sides.push_back(std::move(side));
  }
  out.mcts = StudyRankConfig(a, a.rollouts.front(), false).mcts;
  RA_TRY(RunDqnSide(a, rewards, executors, progress, out));
  for (MctsSide& side : out.sides) Agree(a, out, side);
  out.total_cpu_s = out.train_cpu_s + out.eval_cpu_s;
  for (const MctsSide& side : out.sides) out.total_cpu_s += side.speed_cpu_s + side.budget_cpu_s;
  return out;
}

}  // namespace ra::experiments
