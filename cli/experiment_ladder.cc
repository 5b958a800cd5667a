#include "cli/experiment_ladder.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <memory>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "baselines/reference_policies.h"
#include "cli/cli_io.h"
#include "cli/command_registry.h"
#include "cli/experiment_agents.h"
#include "cli/experiment_compare.h"
#include "cli/progress_bar.h"
#include "cli/spec_files.h"
#include "common/cpu_time.h"
#include "common/parallel.h"
#include "common/rng.h"
#include "common/stats.h"
#include "dqn/dqn_policy.h"
#include "mcts/ladder.h"

namespace ra::cli {
namespace {

// One side's episodes at one level: [reward][agent][track] (MCTS has one "agent").
struct LevelScores {
  std::vector<std::vector<std::vector<double>>> steps;
  std::vector<std::vector<std::vector<double>>> abs_d;
};

using Draw = std::vector<int>;  // resampled indices

Draw Identity(int n) {
  Draw d(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) d[static_cast<std::size_t>(i)] = i;
  return d;
}

Draw Resample(int n, Rng& rng) {
  Draw d(static_cast<std::size_t>(n));
  for (int& i : d) i = static_cast<int>(rng.Below(static_cast<std::uint32_t>(n)));
  return d;
}

// Per-reward mean (over the drawn agents and tracks) of steps / max_steps and of |d|.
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

struct TauCi {
  Comparison point;
  double lo = NAN, hi = NAN;  // percentile 95 % interval of τ on the orders
  int defined = 0;            // resamples where τ was defined
};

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

std::string Tau(double t) { return std::isfinite(t) ? fmt::format("{:+.2f}", t) : "undefined"; }
nlohmann::json Num(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

nlohmann::json TauJson(const TauCi& t) {
  return {{"tau_orders", Num(t.point.orders.tau_b)},
          {"tau_orders_ci95", {Num(t.lo), Num(t.hi)}},
          {"tau_b_scores", Num(t.point.steps.tau_b)},
          {"concordant", t.point.orders.concordant},
          {"discordant", t.point.orders.discordant},
          {"mcts_order", t.point.first.names},
          {"dqn_order", t.point.second.names},
          {"bootstrap_defined", t.defined}};
}

std::string TauLine(const TauCi& t) {
  return fmt::format("τ on orders **{}** [95 % CI {}, {}] ({} concordant / {} discordant pairs); τ-b on the "
                     "scores {}",
                     Tau(t.point.orders.tau_b), Tau(t.lo), Tau(t.hi), t.point.orders.concordant,
                     t.point.orders.discordant, Tau(t.point.steps.tau_b));
}

std::string Join(const std::vector<std::string>& names, const char* sep = " > ") {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : sep) + n;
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

struct DqnLevel {
  LevelScores scores;
  double train_cpu_s = 0, eval_cpu_s = 0;
  std::int64_t train_steps = 0;
};

// Trains every reward × seed at `env` with `steps` and evaluates greedily on the plan.
Result<DqnLevel> TrainAndEvaluate(const LadderStudyArgs& a, const std::vector<LoadedSpec>& specs,
                                  const sim::EnvConfig& env, std::int64_t steps, const std::string& label) {
  dqn::DqnConfig base;
  base.env = env;
  base.steps = steps;
  base.frame_stack = a.frame_stack;
  auto variant = VariantByName(a.variant, base);
  if (!variant) return std::unexpected(variant.error());
  DqnLevel out;
  double cpu0 = ProcessCpuSeconds();
  Result<VariantAgents> agents = MakeError(ErrorKind::kInternal, "not_run", "not run");
  {
    ProgressBar bar(fmt::format("DQN {}: training {} agents", label, specs.size() * static_cast<std::size_t>(a.train_seeds)));
    agents = TrainVariant(*variant, specs, a.train_seeds, a.threads, bar.Callback());
  }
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

std::string LevelLabel(const mcts::LadderConfig& l, double v) {
  return l.axis == mcts::LadderAxis::kIterations ? fmt::format("{}", static_cast<int>(v)) : fmt::format("{:g}", v);
}

// Markdown table: reward × level mean steps for both sides.
std::string MeansTable(const std::vector<std::string>& names, const std::vector<std::string>& levels,
                       const std::vector<LevelScores>& mcts_side, const std::vector<LevelScores>& dqn_side,
                       double max_steps, const std::string& mcts_head, const std::string& dqn_head) {
  std::string t = "| reward |";
  std::size_t columns = 0;
  if (!mcts_side.empty()) {
    for (const auto& l : levels) t += fmt::format(" {} {} |", mcts_head, l);
    columns += levels.size();
  }
  if (!dqn_side.empty()) {
    for (const auto& l : levels) t += fmt::format(" {} {} |", dqn_head, l);
    columns += levels.size();
  }
  t += "\n|---|";
  for (std::size_t i = 0; i < columns; ++i) t += "---|";
  t += "\n";
  std::vector<std::vector<double>> ms, ds, md, dd;
  for (const auto& l : mcts_side) {
    std::vector<double> s, d;
    LevelMeans(l, Identity(1), Identity(static_cast<int>(l.steps[0][0].size())), max_steps, s, d);
    ms.push_back(s);
    md.push_back(d);
  }
  for (const auto& l : dqn_side) {
    std::vector<double> s, d;
    LevelMeans(l, Identity(static_cast<int>(l.steps[0].size())), Identity(static_cast<int>(l.steps[0][0].size())),
               max_steps, s, d);
    ds.push_back(s);
    dd.push_back(d);
  }
  for (std::size_t r = 0; r < names.size(); ++r) {
    t += "| " + names[r] + " |";
    for (std::size_t l = 0; l < ms.size(); ++l) t += fmt::format(" {:.0f} ({:.3f}) |", ms[l][r] * max_steps, md[l][r]);
    for (std::size_t l = 0; l < ds.size(); ++l) t += fmt::format(" {:.0f} ({:.3f}) |", ds[l][r] * max_steps, dd[l][r]);
    t += "\n";
  }
  return t;
}

// The MCTS side for one rollout policy, and its agreement with the DQN side.
struct MctsSide {
  std::string rollout;
  std::vector<LevelScores> speed, budget;
  nlohmann::json speed_ladder, budget_ladder;
  double speed_cpu_s = 0, budget_cpu_s = 0, one_ranking_cpu_s = 0;
  std::vector<TauCi> per_level;
  TauCi areas, budget_tau;
};

}  // namespace

int RunLadderStudy(const LadderStudyArgs& a) {
  if (a.train_seeds < 2 || a.train_seeds > 20 || a.tracks < 2 || a.tracks > 10000 || a.bootstrap < 100 ||
      a.dqn_checkpoints.size() < 2) {
    std::fprintf(stderr, "error: need 2..20 training seeds, 2..10000 tracks, >= 100 bootstrap resamples and "
                         ">= 2 DQN checkpoints\n");
    return kExitUsage;
  }
  for (std::size_t i = 0; i < a.dqn_checkpoints.size(); ++i) {
    if (a.dqn_checkpoints[i] < 1000 || (i > 0 && a.dqn_checkpoints[i] <= a.dqn_checkpoints[i - 1])) {
      std::fprintf(stderr, "error: --dqn-checkpoints must be increasing training budgets >= 1000 steps\n");
      return kExitUsage;
    }
  }
  auto specs = LoadSpecs(a.specs);
  if (!specs) return kExitFailure;
  std::vector<std::string> names;
  std::vector<mcts::Candidate> candidates;
  for (const LoadedSpec& s : *specs) {
    names.push_back(s.name);
    candidates.push_back({s.name, s.reward});
  }
  const double max_steps = a.max_steps;
  const double cpu_start = ProcessCpuSeconds();

  // --- MCTS, per rollout policy: the speed ladder and the budget ladder, full grid (no
  // early stop: the agreement needs every level of every reward).
  mcts::RankConfig rc;
  rc.env.max_steps = a.max_steps;
  rc.seed0 = a.seed0;
  rc.tracks = a.tracks;
  rc.threads = a.threads;
  rc.mcts.iterations = a.iterations;
  rc.references = false;
  std::vector<MctsSide> sides;
  for (mcts::RolloutPolicy rollout : a.rollouts) {
    rc.mcts.rollout = rollout;
    const std::string name(mcts::RolloutName(rollout));
    const auto rank = [&](mcts::LadderConfig ladder, double speed, const std::string& what) {
      mcts::RankConfig c = rc;
      c.env.speed = speed;
      ladder.early_stop = false;
      c.ladder = ladder;
      ProgressBar bar("MCTS (" + name + " rollouts) " + what);
      RunControl control;
      control.on_progress = bar.Callback();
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
    if (!speed_rank || !budget_rank) {
      std::fprintf(stderr, "error: %s\n", (speed_rank ? budget_rank : speed_rank).error().message.c_str());
      return kExitFailure;
    }
    if (!speed_rank->failed.empty() || !budget_rank->failed.empty()) {
      std::fprintf(stderr, "error: a reward is not finite (rank it for details)\n");
      return kExitFailure;
    }
    side.speed = MctsLevels(*speed_rank->ladder, names);
    side.budget = MctsLevels(*budget_rank->ladder, names);
    side.speed_ladder = mcts::ToJson(*speed_rank->ladder);
    side.budget_ladder = mcts::ToJson(*budget_rank->ladder);
    side.one_ranking_cpu_s = speed_rank->ladder->levels[0]->candidate_cpu_s;
    sides.push_back(std::move(side));
  }
  rc.mcts.rollout = a.rollouts.front();

  // --- DQN: agents trained at every speed level, and at the budget speed with every
  // training budget (the speed ladder's agents are reused where they match).
  std::vector<LevelScores> dqn_speed, dqn_budget;
  double train_cpu = 0, eval_cpu = 0;
  std::int64_t train_steps = 0;
  std::vector<double> level_train_cpu;
  // Trains and evaluates one DQN level into `out`, adding its cost to the totals.
  const auto run_level = [&](double speed, std::int64_t steps, const std::string& label,
                             std::vector<LevelScores>& out) {
    sim::EnvConfig env = rc.env;
    env.speed = speed;
    auto level = TrainAndEvaluate(a, *specs, env, steps, label);
    if (!level) {
      std::fprintf(stderr, "error: %s\n", level.error().message.c_str());
      return false;
    }
    train_cpu += level->train_cpu_s;
    eval_cpu += level->eval_cpu_s;
    train_steps += level->train_steps;
    level_train_cpu.push_back(level->train_cpu_s);
    out.push_back(std::move(level->scores));
    return true;
  };
  for (double speed : a.speed_ladder.levels) {
    if (!run_level(speed, a.dqn_steps, fmt::format("{:g} m/s", speed), dqn_speed)) return kExitFailure;
  }
  for (std::int64_t budget : a.dqn_checkpoints) {
    const auto& levels = a.speed_ladder.levels;
    const auto same = std::find(levels.begin(), levels.end(), a.budget_speed);
    if (budget == a.dqn_steps && same != levels.end()) {
      dqn_budget.push_back(dqn_speed[static_cast<std::size_t>(same - levels.begin())]);
      continue;
    }
    if (!run_level(a.budget_speed, budget, fmt::format("{} steps", budget), dqn_budget)) return kExitFailure;
  }

  // --- Agreement with bootstrap CIs over tracks and training seeds, per rollout policy.
  const int n_levels = static_cast<int>(a.speed_ladder.levels.size());
  for (MctsSide& side : sides) {
    for (int l = 0; l < n_levels; ++l) {
      side.per_level.push_back(BootstrapTau(names, a.tracks, a.train_seeds, a.bootstrap, MixSeed(a.seed0, 100 + l),
                                            [&](const Draw& sd, const Draw& tr) {
                                              return std::make_pair(OneLevel(side.speed[l], sd, tr, max_steps),
                                                                    OneLevel(dqn_speed[l], sd, tr, max_steps));
                                            }));
    }
    side.areas = BootstrapTau(names, a.tracks, a.train_seeds, a.bootstrap, MixSeed(a.seed0, 200),
                              [&](const Draw& sd, const Draw& tr) {
                                return std::make_pair(AreaScores(side.speed, sd, tr, max_steps),
                                                      AreaScores(dqn_speed, sd, tr, max_steps));
                              });
    side.budget_tau = BootstrapTau(names, a.tracks, a.train_seeds, a.bootstrap, MixSeed(a.seed0, 300),
                                   [&](const Draw& sd, const Draw& tr) {
                                     return std::make_pair(AreaScores(side.budget, sd, tr, max_steps),
                                                           AreaScores(dqn_budget, sd, tr, max_steps));
                                   });
  }
  const MctsSide& main_side = sides.front();
  const std::vector<LevelScores>& mcts_speed = main_side.speed;
  const std::vector<LevelScores>& mcts_budget = main_side.budget;
  const std::vector<TauCi>& per_level = main_side.per_level;
  const TauCi& areas = main_side.areas;
  const TauCi& budget = main_side.budget_tau;
  const double total_cpu = ProcessCpuSeconds() - cpu_start;
  double mcts_cpu = 0;
  for (const MctsSide& side : sides) mcts_cpu += side.speed_cpu_s + side.budget_cpu_s;
  const double mcts_speed_cpu = main_side.speed_cpu_s, mcts_budget_cpu = main_side.budget_cpu_s;
  const double one_ranking_cpu = main_side.one_ranking_cpu_s;
  const double one_training_cpu = level_train_cpu.front() / a.train_seeds;  // each reward once

  // --- results.json
  nlohmann::json levels_json = nlohmann::json::array();
  for (int l = 0; l < n_levels; ++l) {
    nlohmann::json j = TauJson(per_level[static_cast<std::size_t>(l)]);
    j["speed"] = a.speed_ladder.levels[static_cast<std::size_t>(l)];
    levels_json.push_back(j);
  }
  nlohmann::json rollouts_json = nlohmann::json::object();
  for (const MctsSide& side : sides) {
    nlohmann::json lv = nlohmann::json::array();
    for (int l = 0; l < n_levels; ++l) {
      nlohmann::json j = TauJson(side.per_level[static_cast<std::size_t>(l)]);
      j["speed"] = a.speed_ladder.levels[static_cast<std::size_t>(l)];
      lv.push_back(j);
    }
    rollouts_json[side.rollout] = {{"per_level", lv},
                                   {"areas", TauJson(side.areas)},
                                   {"budget_areas", TauJson(side.budget_tau)},
                                   {"speed_ladder_cpu_s", side.speed_cpu_s},
                                   {"budget_ladder_cpu_s", side.budget_cpu_s},
                                   {"speed_ladder", side.speed_ladder},
                                   {"budget_ladder", side.budget_ladder}};
  }
  nlohmann::json budget_levels = nlohmann::json::array();
  for (auto b : a.dqn_checkpoints) budget_levels.push_back(b);
  const nlohmann::json results = {
      {"config",
       {{"command", a.command_line},
        {"specs", a.specs},
        {"tracks", a.tracks},
        {"seed0", a.seed0},
        {"max_steps", a.max_steps},
        {"speed_ladder", mcts::ToJson(a.speed_ladder)},
        {"budget_ladder", mcts::ToJson(a.budget_ladder)},
        {"budget_speed", a.budget_speed},
        {"dqn_checkpoints", budget_levels},
        {"dqn_steps", a.dqn_steps},
        {"dqn_variant", a.variant},
        {"dqn_frame_stack", a.frame_stack},
        {"train_seeds", a.train_seeds},
        {"mcts", mcts::ToJson(rc.mcts)},
        {"bootstrap_resamples", a.bootstrap}}},
      {"speed_ladder",
       {{"per_level", levels_json}, {"areas", TauJson(areas)}, {"mcts_ladder", main_side.speed_ladder}}},
      {"budget_ladder", {{"areas", TauJson(budget)}, {"mcts_ladder", main_side.budget_ladder}}},
      {"rollouts", rollouts_json},
      {"compute",
       {{"mcts_cpu_s", mcts_cpu},
        {"mcts_speed_ladder_cpu_s", mcts_speed_cpu},
        {"mcts_budget_ladder_cpu_s", mcts_budget_cpu},
        {"dqn_training_cpu_s", train_cpu},
        {"dqn_training_env_steps", train_steps},
        {"dqn_evaluation_cpu_s", eval_cpu},
        {"one_ranking_cpu_s", one_ranking_cpu},
        {"training_each_reward_once_cpu_s", one_training_cpu},
        {"total_cpu_s", total_cpu}}}};

  // --- results.md
  std::vector<std::string> speed_labels, iter_labels, budget_labels;
  for (double v : a.speed_ladder.levels) speed_labels.push_back(LevelLabel(a.speed_ladder, v));
  for (double v : a.budget_ladder.levels) iter_labels.push_back(LevelLabel(a.budget_ladder, v));
  for (auto b : a.dqn_checkpoints) budget_labels.push_back(fmt::format("{}k", b / 1000));
  std::string md = "# Ranking agreement across difficulty ladders: MCTS vs trained DQN agents\n\n";
  md += "Generated by `rewardaudit experiment ranking-agreement --ladder ...` (cli/experiment_ladder.cc); every "
        "number is in results.json; README.md in this folder discusses them.\n\n";
  md += fmt::format("Command: `{}`\n\n", a.command_line);
  md += fmt::format("- Rewards: {}.\n", Join(names));
  md += fmt::format("- Evaluation tracks: seeds {} … {} ({} tracks, at most {} steps), shared by both sides at "
                    "every level.\n", a.seed0, a.seed0 + static_cast<std::uint64_t>(a.tracks) - 1, a.tracks, a.max_steps);
  md += fmt::format("- MCTS: {} iterations per decision, H {}, c {}, normalize {}, rollout {}; full grid "
                    "(no early stop).\n", rc.mcts.iterations, rc.mcts.depth, rc.mcts.c, rc.mcts.normalize,
                    mcts::RolloutName(rc.mcts.rollout));
  md += fmt::format("- DQN: variant `{}`, frame_stack {}, SPEC defaults, {} training seeds per reward and level, {} "
                    "steps, trained at the level's speed; greedy evaluation.\n", a.variant, a.frame_stack,
                    a.train_seeds, a.dqn_steps);
  md += fmt::format("- Orders: by mean steps, ties by mean |d| (per level); by area under mean normalised steps "
                    "over the levels, ties by mean |d| (ladders). τ is Kendall's τ-b between the two orders; the "
                    "95 % CI is a percentile bootstrap ({} resamples) over evaluation tracks and training seeds.\n",
                    a.bootstrap);
  md += "\n## Speed ladder\n\nMean steps (mean |d|, m) per reward and speed (m/s):\n\n";
  md += MeansTable(names, speed_labels, mcts_speed, dqn_speed, max_steps, "MCTS", "DQN");
  md += "\n| speed | MCTS order | DQN order | agreement |\n|---|---|---|---|\n";
  for (int l = 0; l < n_levels; ++l) {
    const TauCi& t = per_level[static_cast<std::size_t>(l)];
    md += fmt::format("| {} | {} | {} | {} |\n", speed_labels[static_cast<std::size_t>(l)], Join(t.point.first.names),
                      Join(t.point.second.names), TauLine(t));
  }
  md += fmt::format("\n**On the ladder areas:** MCTS {} ; DQN {} — {}.\n", Join(areas.point.first.names),
                    Join(areas.point.second.names), TauLine(areas));
  md += "\n## Planning budget against learning speed\n\n";
  md += fmt::format("MCTS at {:g} m/s with iterations {}; DQN at {:g} m/s after {} training steps. Mean steps (mean "
                    "|d|):\n\n", a.budget_speed, Join(iter_labels, ", "), a.budget_speed, Join(budget_labels, ", "));
  md += MeansTable(names, iter_labels, mcts_budget, {}, max_steps, "K", "");
  md += "\n";
  md += MeansTable(names, budget_labels, {}, dqn_budget, max_steps, "", "DQN");
  md += fmt::format("\nArea over the iterations ladder (MCTS) against area over the training budgets (DQN): MCTS {} ; "
                    "DQN {} — {}.\n", Join(budget.point.first.names), Join(budget.point.second.names), TauLine(budget));
  if (sides.size() > 1) {
    md += "\n## Rollout policies\n\nThe same DQN agents against MCTS with each rollout policy (τ on orders with "
          "95 % CI):\n\n| rollout | MCTS order by speed-ladder area |";
    for (const auto& l : speed_labels) md += fmt::format(" τ at {} m/s |", l);
    md += " τ on areas | τ planning vs learning | MCTS CPU-s |\n|---|---|";
    for (std::size_t i = 0; i < speed_labels.size(); ++i) md += "---|";
    md += "---|---|---|\n";
    for (const MctsSide& side : sides) {
      const auto cell = [](const TauCi& t) {
        return fmt::format("{} [{}, {}]", Tau(t.point.orders.tau_b), Tau(t.lo), Tau(t.hi));
      };
      md += fmt::format("| {} | {} |", side.rollout, Join(side.areas.point.first.names));
      for (const TauCi& t : side.per_level) md += " " + cell(t) + " |";
      md += fmt::format(" {} | {} | {:.1f} |\n", cell(side.areas), cell(side.budget_tau),
                        side.speed_cpu_s + side.budget_cpu_s);
    }
    md += "\nMean steps (mean |d|) of MCTS per rollout policy on the speed ladder:\n\n";
    for (const MctsSide& side : sides) {
      md += "*" + side.rollout + "*\n\n" + MeansTable(names, speed_labels, side.speed, {}, max_steps, "MCTS", "") + "\n";
    }
  }
  md += "\n## Compute (process CPU seconds)\n\n| side | CPU-s |\n|---|---|\n";
  md += fmt::format("| MCTS ({} rollouts), speed ladder ({} levels × {} rewards × {} tracks) | {:.1f} |\n",
                    main_side.rollout, n_levels, names.size(), a.tracks, mcts_speed_cpu);
  md += fmt::format("| MCTS, budget ladder ({} levels) | {:.1f} |\n", a.budget_ladder.levels.size(), mcts_budget_cpu);
  if (sides.size() > 1) md += fmt::format("| MCTS, all rollout policies, both ladders | {:.1f} |\n", mcts_cpu);
  md += fmt::format("| DQN training ({} env steps in all) | {:.1f} |\n", train_steps, train_cpu);
  md += fmt::format("| DQN evaluation | {:.1f} |\n", eval_cpu);
  md += fmt::format("| whole study | {:.1f} |\n", total_cpu);
  md += fmt::format("\nOne ranking ({} rewards × {} tracks at {} m/s): {:.1f} CPU-s; training each reward once "
                    "(one seed, {} steps, same speed): {:.1f} CPU-s; ratio {:.2f}.\n", names.size(), a.tracks,
                    speed_labels.front(), one_ranking_cpu, a.dqn_steps, one_training_cpu,
                    one_training_cpu > 0 ? one_ranking_cpu / one_training_cpu : 0.0);

  return WriteExperimentResults(a.out_dir, results, md);
}

}  // namespace ra::cli
