// `rewardaudit experiment ranking-agreement`: the product's central claim measured
// (SPEC §5, issue 5 item 6). Trains DQN agents per paper reward and training seed — for each
// DQN variant (the SPEC network on the paper's observation, and the same network that also
// sees the steering angle) — evaluates them on the tracks the MCTS ranking drives, runs the
// MCTS ranking, at the training speed and at raised speeds (paper §6 probes agents at a
// higher longitudinal speed than they were trained at), and reports the orders side by side,
// per-reward means with 95 % intervals, Kendall's τ and the compute each side spent.
// Writes results.json and results.md into --out-dir.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "baselines/reference_policies.h"
#include "cli/cli_io.h"
#include "cli/command_registry.h"
#include "cli/experiment_agents.h"
#include "cli/experiment_compare.h"
#include "cli/experiment_ladder.h"
#include "cli/progress_bar.h"
#include "cli/spec_files.h"
#include "common/check.h"
#include "common/parallel.h"
#include "mcts/ladder_config.h"
#include "mcts/rank.h"

namespace ra::cli {
namespace {

struct ExperimentArgs {
  std::string specs_dir = "reward/specs";
  std::string out_dir = "experiments/ranking_agreement";
  int tracks = 100;
  std::uint64_t seed0 = 0;
  std::int64_t dqn_steps = 200000;
  int train_seeds = 3;
  std::vector<std::string> variants = {"spec", "steering"};
  bool variants_given = false;  // --dqn-variants on the command line
  int frame_stack = 1;
  std::vector<double> speeds = {10.0, 15.0};
  int iterations = 200;
  int max_steps = 1000;
  int threads = 0;
  std::string command_line;
  // The ladder study (cli/experiment_ladder.h) runs when --ladder is given.
  std::string ladder;
  std::string budget_ladder = "iterations=5,10,20,50,200";
  std::vector<std::int64_t> dqn_checkpoints = {25000, 50000, 100000, 200000};
  double budget_speed = 10.0;
  std::vector<std::string> spec_files;
  int bootstrap = 1000;
  std::vector<std::string> rollouts = {"random"};
};

int RunLadder(const ExperimentArgs& a) {
  LadderStudyArgs s;
  auto speed = mcts::ParseLadder(a.ladder);
  auto budget = mcts::ParseLadder(a.budget_ladder);
  if (!speed || !budget) {
    const Error& e = speed ? budget.error() : speed.error();
    std::fprintf(stderr, "error: %s: %s\n", e.field.c_str(), e.message.c_str());
    return kExitUsage;
  }
  if (speed->axis != mcts::LadderAxis::kSpeed || budget->axis != mcts::LadderAxis::kIterations) {
    std::fprintf(stderr, "error: --ladder must be a speed ladder and --budget-ladder an iterations ladder\n");
    return kExitUsage;
  }
  s.speed_ladder = *speed;
  s.budget_ladder = *budget;
  s.specs = a.spec_files;
  if (s.specs.empty()) {
    for (int r = 1; r <= 5; ++r) s.specs.push_back(a.specs_dir + "/paper_r" + std::to_string(r) + ".rwd");
  }
  s.out_dir = a.out_dir;
  s.dqn_checkpoints = a.dqn_checkpoints;
  s.budget_speed = a.budget_speed;
  s.tracks = a.tracks;
  s.seed0 = a.seed0;
  s.dqn_steps = a.dqn_steps;
  s.train_seeds = a.train_seeds;
  // The ladder study trains one variant. Unless asked otherwise it is the one that learns
  // the task (issue 17): the first run of the study used the two-variant default's first,
  // the paper observation, whose agents leave the lane within ~60 steps.
  if (a.variants_given && a.variants.size() != 1) {
    std::fprintf(stderr, "error: --dqn-variants: the ladder study trains one variant (spec or steering)\n");
    return kExitUsage;
  }
  s.variant = a.variants_given ? a.variants.front() : "steering";
  s.frame_stack = a.frame_stack;
  s.iterations = a.iterations;
  s.max_steps = a.max_steps;
  s.threads = a.threads;
  s.bootstrap = a.bootstrap;
  s.rollouts.clear();
  for (const std::string& name : a.rollouts) {
    auto r = mcts::RolloutFromName(name);
    if (!r) {
      std::fprintf(stderr, "error: --rollouts: %s\n", r.error().message.c_str());
      return kExitUsage;
    }
    s.rollouts.push_back(*r);
  }
  s.command_line = a.command_line;
  return RunLadderStudy(s);
}

std::string Tau(double t) { return std::isnan(t) ? "undefined" : fmt::format("{:+.2f}", t); }

nlohmann::json JsonNumber(double v) { return std::isnan(v) ? nlohmann::json() : nlohmann::json(v); }

nlohmann::json ToJson(const experiments::KendallTau& k) {
  return {{"tau_b", JsonNumber(k.tau_b)}, {"concordant", k.concordant}, {"discordant", k.discordant}};
}

nlohmann::json ToJson(const DqnRow& d) {
  return {{"mean_steps", d.mean_steps},       {"ci95", {d.ci95.lo, d.ci95.hi}},
          {"median_steps", d.median_steps},   {"success_rate", d.success_rate},
          {"mean_abs_d", d.mean_abs_d},       {"mean_return", d.mean_return},
          {"seed_mean_steps", d.seed_means},  {"sim_steps", d.sim_steps},
          {"wall_s", d.wall_s}};
}

std::string Steps(double mean, const Interval95& ci) {
  return fmt::format("{:.1f} [{:.1f}, {:.1f}]", mean, ci.lo, ci.hi);
}

struct SpeedResult {
  nlohmann::json json;
  std::string markdown;
  std::vector<std::string> summary;
  double mcts_wall = 0, dqn_eval_wall = 0;
  std::int64_t mcts_steps = 0, dqn_eval_steps = 0;
};

Result<SpeedResult> RunSpeed(const ExperimentArgs& a, double speed, const std::vector<LoadedSpec>& specs,
                             const std::vector<VariantAgents>& variants, const sim::EnvConfig& train_env) {
  const std::size_t n = specs.size();
  std::vector<std::string> names;
  for (const auto& s : specs) names.push_back(s.name);
  sim::EvaluationPlan plan;
  plan.env = train_env;
  plan.env.speed = speed;
  plan.seed0 = a.seed0;
  plan.tracks = a.tracks;
  plan.threads = a.threads;
  if (auto v = plan.env.Validate(); !v) return std::unexpected(v.error());
  SpeedResult out;

  // --- DQN evaluation on the ranking's tracks.
  std::vector<std::vector<DqnRow>> dqn(variants.size());
  for (std::size_t v = 0; v < variants.size(); ++v) {
    auto rows = EvaluateVariant(variants[v], specs, plan);
    if (!rows) return std::unexpected(rows.error());
    dqn[v] = std::move(*rows);
    for (const DqnRow& r : dqn[v]) {
      out.dqn_eval_wall += r.wall_s;
      out.dqn_eval_steps += r.sim_steps;
    }
  }

  // --- MCTS ranking on the same tracks.
  mcts::RankConfig rc;
  rc.env = plan.env;
  rc.seed0 = a.seed0;
  rc.tracks = a.tracks;
  rc.threads = a.threads;
  rc.mcts.iterations = a.iterations;
  std::vector<mcts::Candidate> candidates;
  for (const LoadedSpec& s : specs) candidates.push_back({s.name, s.reward});
  Result<mcts::RankReport> report = MakeError(ErrorKind::kInternal, "not_run", "not run");
  {
    ProgressBar bar(fmt::format("MCTS ranking at {} m/s", speed));
    RunControl control;
    control.on_progress = bar.Callback();
    report = mcts::Rank(candidates, rc, control, baselines::StandardReferences());
  }
  if (!report) return std::unexpected(report.error());
  out.mcts_wall = report->wall_s;
  out.mcts_steps = report->sim_steps;
  std::vector<const mcts::RankedRow*> mcts_rows(n, nullptr);
  for (const mcts::RankedRow& row : report->ranking) {
    for (std::size_t r = 0; r < n; ++r) {
      if (row.stats.name == names[r]) mcts_rows[r] = &row;
    }
  }
  SideScores mcts_scores;
  for (std::size_t r = 0; r < n; ++r) {
    RA_CHECK(mcts_rows[r] != nullptr);
    mcts_scores.mean_steps.push_back(mcts_rows[r]->stats.mean_steps);
    mcts_scores.mean_abs_d.push_back(mcts_rows[r]->stats.mean_abs_d);
  }
  std::vector<Comparison> cmp;
  for (const auto& rows : dqn) {
    SideScores s;
    for (const DqnRow& r : rows) {
      s.mean_steps.push_back(r.mean_steps);
      s.mean_abs_d.push_back(r.mean_abs_d);
    }
    cmp.push_back(Compare(names, mcts_scores, s));
  }
  const Order& mcts_order = cmp.front().first;

  // --- JSON.
  nlohmann::json mcts_json = nlohmann::json::array();
  for (std::size_t r = 0; r < n; ++r) {
    const sim::PolicyStats& m = mcts_rows[r]->stats;
    mcts_json.push_back({{"reward", names[r]},
                         {"rank", mcts_order.rank_of[r]},
                         {"mean_steps", m.mean_steps},
                         {"ci95", {m.ci95.lo, m.ci95.hi}},
                         {"median_steps", m.median_steps},
                         {"success_rate", m.success_rate},
                         {"mean_abs_d", m.mean_abs_d},
                         {"mean_return", m.mean_return},
                         {"separated_from_next", mcts_rows[r]->separated_from_next},
                         {"sim_steps", m.sim_steps},
                         {"wall_s", m.wall_s}});
  }
  nlohmann::json dqn_json = nlohmann::json::object();
  for (std::size_t v = 0; v < variants.size(); ++v) {
    nlohmann::json rows = nlohmann::json::array();
    for (std::size_t r = 0; r < n; ++r) {
      nlohmann::json row = ToJson(dqn[v][r]);
      row["reward"] = names[r];
      row["rank"] = cmp[v].second.rank_of[r];
      rows.push_back(row);
    }
    dqn_json[variants[v].variant.name] = {{"order", cmp[v].second.names},
                                          {"rows", rows},
                                          {"kendall_tau_b_steps", ToJson(cmp[v].steps)},
                                          {"kendall_tau_orders", ToJson(cmp[v].orders)},
                                          {"kendall_tau_b_abs_d", ToJson(cmp[v].abs_d)}};
  }
  nlohmann::json refs = nlohmann::json::array();
  for (const auto& s : report->references) refs.push_back(sim::ToJson(s));
  out.json = {{"speed", speed},
              {"mcts", {{"order", mcts_order.names}, {"rows", mcts_json}}},
              {"dqn", dqn_json},
              {"references", refs},
              {"mcts_wall_s", report->wall_s},
              {"mcts_sim_steps", report->sim_steps},
              {"dqn_eval_wall_s", out.dqn_eval_wall},
              {"dqn_eval_sim_steps", out.dqn_eval_steps}};

  // --- Markdown.
  std::string t = fmt::format("\n## Speed {} m/s{}\n\n", speed,
                              speed == train_env.speed
                                  ? " (training speed)"
                                  : fmt::format(" (agents trained at {} m/s)", train_env.speed));
  t += "| order | MCTS |";
  for (const auto& v : variants) t += " " + v.variant.label + " |";
  t += "\n|---|---|";
  for (std::size_t v = 0; v < variants.size(); ++v) t += "---|";
  t += "\n";
  for (std::size_t k = 0; k < n; ++k) {
    t += fmt::format("| {} | {} |", k + 1, mcts_order.names[k]);
    for (const auto& c : cmp) t += " " + c.second.names[k] + " |";
    t += "\n";
  }
  t += "\nKendall τ between MCTS and each DQN variant — τ-b on mean steps (undefined when one "
       "side ties every reward), τ on the strict orders (steps, then |d|), τ-b on mean |d|:\n\n";
  for (std::size_t v = 0; v < variants.size(); ++v) {
    t += fmt::format("- {}: steps **{}**, orders **{}** ({} concordant / {} discordant of 10), "
                     "|d| **{}**\n",
                     variants[v].variant.label, Tau(cmp[v].steps.tau_b), Tau(cmp[v].orders.tau_b),
                     cmp[v].orders.concordant, cmp[v].orders.discordant, Tau(cmp[v].abs_d.tau_b));
    out.summary.push_back(fmt::format("{} m/s, MCTS vs {}: τ-b steps {}, τ orders {}, τ-b |d| {}",
                                      speed, variants[v].variant.label, Tau(cmp[v].steps.tau_b),
                                      Tau(cmp[v].orders.tau_b), Tau(cmp[v].abs_d.tau_b)));
  }
  t += "\n| reward | MCTS rank | MCTS mean steps [95% CI] | MCTS success | MCTS \\|d\\| | MCTS vs next |";
  for (const auto& v : variants) {
    t += fmt::format(" {0} rank | {0} mean steps [95% CI] | per-seed means | success | \\|d\\| |", v.variant.label);
  }
  t += "\n|---|---|---|---|---|---|";
  for (std::size_t v = 0; v < variants.size(); ++v) t += "---|---|---|---|---|";
  t += "\n";
  for (std::size_t r = 0; r < n; ++r) {
    const sim::PolicyStats& m = mcts_rows[r]->stats;
    const bool last = mcts_rows[r]->rank == static_cast<int>(n);
    t += fmt::format("| {} | {} | {} | {:.0f}% | {:.3f} | {} |", names[r], mcts_order.rank_of[r],
                     Steps(m.mean_steps, m.ci95), 100 * m.success_rate, m.mean_abs_d,
                     last ? "—" : (mcts_rows[r]->separated_from_next ? "separated" : "not separated"));
    for (std::size_t v = 0; v < variants.size(); ++v) {
      const DqnRow& d = dqn[v][r];
      std::string seeds;
      for (double x : d.seed_means) seeds += fmt::format("{}{:.0f}", seeds.empty() ? "" : " / ", x);
      t += fmt::format(" {} | {} | {} | {:.0f}% | {:.3f} |", cmp[v].second.rank_of[r],
                       Steps(d.mean_steps, d.ci95), seeds, 100 * d.success_rate, d.mean_abs_d);
    }
    t += "\n";
  }
  if (!report->references.empty()) {
    t += "\nReferences on the same tracks:";
    for (const auto& s : report->references) {
      t += fmt::format(" {} {:.1f} steps (|d| {:.3f});", s.name, s.mean_steps, s.mean_abs_d);
    }
    t += "\n";
  }
  t += fmt::format("\nCompute at this speed: MCTS {:.1f} s (summed over threads), {} simulator "
                   "steps; DQN evaluation {:.1f} s, {} simulator steps.\n",
                   report->wall_s, report->sim_steps, out.dqn_eval_wall, out.dqn_eval_steps);
  out.markdown = std::move(t);
  return out;
}

int RunExperiment(const ExperimentArgs& a) {
  const std::vector<std::string> kNames = {"paper_r1", "paper_r2", "paper_r3", "paper_r4", "paper_r5"};
  if (a.train_seeds < 1 || a.train_seeds > 20 || a.tracks < 2 || a.tracks > 10000 || a.speeds.empty() ||
      a.variants.empty()) {
    std::fprintf(stderr, "error: need 1..20 training seeds, 2..10000 tracks, a speed and a DQN variant\n");
    return kExitUsage;
  }
  std::vector<std::string> paths;
  for (const auto& n : kNames) paths.push_back(a.specs_dir + "/" + n + ".rwd");
  auto specs = LoadSpecs(paths);
  if (!specs) return kExitFailure;
  const auto t_start = std::chrono::steady_clock::now();

  dqn::DqnConfig base;
  base.steps = a.dqn_steps;
  base.frame_stack = a.frame_stack;
  base.env.max_steps = a.max_steps;
  std::vector<DqnVariant> wanted;
  for (const std::string& name : a.variants) {
    auto v = VariantByName(name, base);
    if (!v) {
      std::fprintf(stderr, "error: %s\n", v.error().message.c_str());
      return kExitUsage;
    }
    wanted.push_back(std::move(*v));
  }
  for (double speed : a.speeds) {
    sim::EnvConfig env = base.env;
    env.speed = speed;
    if (auto s = env.Validate(); !s) {
      std::fprintf(stderr, "error: --speeds: %s\n", s.error().message.c_str());
      return kExitUsage;
    }
  }
  std::vector<VariantAgents> variants;
  for (const DqnVariant& v : wanted) {
    ProgressBar bar(fmt::format("training {} agents ({})", specs->size() * static_cast<std::size_t>(a.train_seeds),
                                v.name));
    auto agents = TrainVariant(v, *specs, a.train_seeds, a.threads, bar.Callback());
    if (!agents) {
      std::fprintf(stderr, "error: %s\n", agents.error().message.c_str());
      return kExitFailure;
    }
    variants.push_back(std::move(*agents));
  }
  double train_elapsed = 0, train_summed = 0;
  std::int64_t train_steps = 0;
  nlohmann::json training_json = nlohmann::json::array();
  nlohmann::json variants_json = nlohmann::json::object();
  for (const VariantAgents& v : variants) {
    train_elapsed += v.elapsed_s;
    for (std::size_t i = 0; i < v.agents.size(); ++i) {
      const dqn::TrainResult& t = v.agents[i];
      train_summed += t.wall_s;
      train_steps += t.env_steps;
      training_json.push_back({{"variant", v.variant.name},
                               {"reward", kNames[i / static_cast<std::size_t>(v.seeds)]},
                               {"seed", t.config.seed},
                               {"episodes", t.episodes},
                               {"wall_s", t.wall_s},
                               {"steps_per_s", t.steps_per_s}});
    }
    variants_json[v.variant.name] = {{"label", v.variant.label}, {"dqn", dqn::ToJson(v.variant.config)}};
  }

  nlohmann::json per_speed = nlohmann::json::array();
  std::string md_tables;
  std::vector<std::string> summary;
  double dqn_eval_wall = 0, mcts_wall = 0;
  std::int64_t dqn_eval_steps = 0, mcts_steps = 0;
  for (double speed : a.speeds) {
    auto r = RunSpeed(a, speed, *specs, variants, base.env);
    if (!r) {
      std::fprintf(stderr, "error: %s\n", r.error().message.c_str());
      return r.error().kind == ErrorKind::kInvalidArgument ? kExitUsage : kExitFailure;
    }
    per_speed.push_back(r->json);
    md_tables += r->markdown;
    summary.insert(summary.end(), r->summary.begin(), r->summary.end());
    dqn_eval_wall += r->dqn_eval_wall;
    dqn_eval_steps += r->dqn_eval_steps;
    mcts_wall += r->mcts_wall;
    mcts_steps += r->mcts_steps;
  }
  const double total_wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  const int threads = a.threads == 0 ? DefaultThreads() : a.threads;

  const nlohmann::json config = {{"command", a.command_line},
                                 {"specs", paths},
                                 {"tracks", a.tracks},
                                 {"seed0", a.seed0},
                                 {"speeds", a.speeds},
                                 {"max_steps", a.max_steps},
                                 {"train_seeds", a.train_seeds},
                                 {"dqn_variants", variants_json},
                                 {"mcts", mcts::ToJson(mcts::MctsConfig{.iterations = a.iterations})},
                                 {"threads", threads}};
  const nlohmann::json compute = {{"dqn_training_wall_s_elapsed", train_elapsed},
                                  {"dqn_training_wall_s_summed", train_summed},
                                  {"dqn_training_sim_steps", train_steps},
                                  {"dqn_evaluation_wall_s", dqn_eval_wall},
                                  {"dqn_evaluation_sim_steps", dqn_eval_steps},
                                  {"mcts_wall_s_summed", mcts_wall},
                                  {"mcts_sim_steps", mcts_steps},
                                  {"total_wall_s", total_wall}};
  const nlohmann::json results = {{"config", config},
                                  {"compute", compute},
                                  {"training", training_json},
                                  {"speeds", per_speed}};

  std::string md = "# Ranking agreement: MCTS vs trained DQN agents\n\n";
  md += "Generated by `rewardaudit experiment ranking-agreement` (cli/cmd_experiment.cc); "
        "every number below is in results.json. README.md in this folder discusses them.\n\n";
  md += fmt::format("Command: `{}`\n\n", a.command_line);
  md += fmt::format("- Rewards: the five paper specs in `{}` (paper_r1 … paper_r5).\n", a.specs_dir);
  md += fmt::format("- Evaluation tracks: seeds {} … {} ({} tracks, {} steps at most), shared by "
                    "MCTS and DQN; default environment otherwise.\n",
                    a.seed0, a.seed0 + static_cast<std::uint64_t>(a.tracks) - 1, a.tracks, a.max_steps);
  md += fmt::format("- DQN: SPEC defaults (64-64 ReLU, lr 5e-4, γ 0.99, replay 100k, batch 64, "
                    "target sync 1000, ε 1→0.05 over 40 %), {} steps, training seeds 0 … {} per "
                    "reward, trained at {} m/s on training tracks disjoint from the evaluation "
                    "seeds; a reward's DQN score is the per-track mean over its {} agents. Variants:",
                    a.dqn_steps, a.train_seeds - 1, base.env.speed, a.train_seeds);
  for (const auto& v : variants) {
    md += fmt::format(" *{}* (`{}`, {} inputs);", v.variant.label, v.variant.name,
                      v.variant.config.LayerSizes().front());
  }
  md += "\n";
  md += fmt::format("- MCTS: SPEC defaults ({} iterations per decision, c 0.7071, rollout depth 30, "
                    "γ 0.99, no normalisation).\n", a.iterations);
  md += "- Orders: by mean steps before leaving the lane, ties by mean |d|.\n";
  md += "\n## Summary\n\n";
  for (const auto& l : summary) md += "- " + l + "\n";
  md += md_tables;
  md += "\n## Compute\n\n| side | wall s | simulator steps |\n|---|---|---|\n";
  md += fmt::format("| DQN training ({} runs; elapsed / summed over runs) | {:.1f} / {:.1f} | {} |\n",
                    training_json.size(), train_elapsed, train_summed, train_steps);
  md += fmt::format("| DQN evaluation (all speeds, summed over threads) | {:.1f} | {} |\n", dqn_eval_wall,
                    dqn_eval_steps);
  md += fmt::format("| MCTS ranking (all speeds, references included, summed over threads) | {:.1f} | {} |\n",
                    mcts_wall, mcts_steps);
  md += fmt::format("\nTotal elapsed time {:.1f} s on {} threads.\n", total_wall, threads);

  return WriteExperimentResults(a.out_dir, results, md);
}

CommandRegistrar reg("experiment", [](CLI::App& app, CliContext& ctx) {
  CLI::App* sub = app.add_subcommand("experiment", "Reproducible experiments");
  sub->require_subcommand(1);
  auto a = std::make_shared<ExperimentArgs>();
  CLI::App* ra = sub->add_subcommand("ranking-agreement",
                                     "Train DQN on the paper rewards and compare with the MCTS ranking");
  ra->add_option("--specs-dir", a->specs_dir, "Directory with paper_r1.rwd … paper_r5.rwd");
  ra->add_option("--out-dir", a->out_dir, "Where results.md and results.json go");
  ra->add_option("--tracks", a->tracks, "Evaluation tracks N (seeds s0..s0+N-1)");
  ra->add_option("--seed", a->seed0, "First evaluation track seed s0");
  ra->add_option("--dqn-steps", a->dqn_steps, "Training steps per agent");
  ra->add_option("--train-seeds", a->train_seeds, "Training seeds per reward");
  ra->add_option("--dqn-variants", a->variants, "DQN variants: spec, steering (comma-separated)")
      ->delimiter(',');
  ra->add_option("--frame-stack", a->frame_stack,
                 "Observations per DQN input (1 = memoryless; 4 with variant spec = the paper-faithful agent)");
  ra->add_option("--speeds", a->speeds, "Evaluation speeds, m/s (comma-separated)")->delimiter(',');
  ra->add_option("--iterations", a->iterations, "MCTS iterations per decision");
  ra->add_option("--max-steps", a->max_steps, "Episode step limit (training and evaluation)");
  ra->add_option("--threads", a->threads, "Threads (0 = all cores)");
  ra->add_option("--specs", a->spec_files, "Reward spec files (default: the five paper rewards)");
  ra->add_option("--ladder", a->ladder,
                 "Run the ladder study over this speed ladder (e.g. speed=10,30,50): DQN agents trained at "
                 "every level, tau per level and on the areas");
  ra->add_option("--budget-ladder", a->budget_ladder, "Ladder study: MCTS iterations ladder");
  ra->add_option("--dqn-checkpoints", a->dqn_checkpoints, "Ladder study: DQN training budgets, steps")
      ->delimiter(',');
  ra->add_option("--budget-speed", a->budget_speed, "Ladder study: speed of the budget comparison, m/s");
  ra->add_option("--rollouts", a->rollouts,
                 "Ladder study: MCTS rollout policies compared against the same agents (first = main)")
      ->delimiter(',');
  ra->add_option("--bootstrap", a->bootstrap, "Ladder study: bootstrap resamples for the tau intervals");
  ra->callback([a, &ctx, ra] {
    a->command_line = "rewardaudit experiment ranking-agreement";
    for (const CLI::Option* o : ra->get_options()) {
      if (o->count() == 0 || o->get_name() == "--help") continue;
      a->command_line += " " + o->get_name();
      std::string joined;
      for (const std::string& r : o->results()) joined += (joined.empty() ? "" : ",") + r;
      a->command_line += " " + joined;
    }
    a->variants_given = ra->get_option("--dqn-variants")->count() > 0;
    ctx.exit_code = a->ladder.empty() ? RunExperiment(*a) : RunLadder(*a);
  });
});

}  // namespace
}  // namespace ra::cli
