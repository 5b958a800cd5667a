// `rewardaudit experiment ranking-agreement`: the product's central claim measured
// (SPEC §5, issue 5 item 6). Trains a DQN agent per paper reward and training seed,
// evaluates every agent on the same evaluation tracks the MCTS ranking drives, runs the
// MCTS ranking, at the default speed and at raised speeds (paper §6 probes agents at a
// higher longitudinal speed than they were trained at), and reports both orders, the
// per-reward means with 95 % intervals, Kendall's τ-b and the compute each side spent.
// Writes results.json and results.md into --out-dir.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "baselines/reference_policies.h"
#include "cli/cli_io.h"
#include "cli/command_registry.h"
#include "cli/progress_bar.h"
#include "cli/spec_files.h"
#include "common/check.h"
#include "common/parallel.h"
#include "common/stats.h"
#include "dqn/dqn_policy.h"
#include "dqn/trainer.h"
#include "experiments/ranking_agreement/kendall.h"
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
  std::vector<double> speeds = {10.0, 15.0};
  int iterations = 200;
  int threads = 0;
  std::string command_line;
};

// One reward's DQN row at one speed: the 3 agents' episodes averaged per track.
struct DqnRow {
  std::string name;
  double mean_steps = 0;
  Interval95 ci95;           // t interval over tracks of the per-track mean over seeds
  double median_steps = 0;
  double success_rate = 0;   // over all agent × track episodes
  double mean_abs_d = 0;
  double mean_return = 0;
  std::vector<double> seed_means;  // each agent's mean steps
  std::vector<double> per_track;   // per track, mean over agents
  std::int64_t sim_steps = 0;
  double wall_s = 0;
};

struct Order {
  std::vector<std::string> names;  // best first
  std::vector<int> rank_of;        // per candidate index, 1 = best
};

// Order by mean steps, ties by mean |d| (the ranking's rule).
Order OrderBy(const std::vector<std::string>& names, const std::vector<double>& steps,
              const std::vector<double>& abs_d) {
  std::vector<int> idx(names.size());
  for (std::size_t i = 0; i < idx.size(); ++i) idx[i] = static_cast<int>(i);
  std::stable_sort(idx.begin(), idx.end(), [&](int a, int b) {
    const auto ua = static_cast<std::size_t>(a), ub = static_cast<std::size_t>(b);
    if (steps[ua] != steps[ub]) return steps[ua] > steps[ub];
    return abs_d[ua] < abs_d[ub];
  });
  Order o;
  o.rank_of.assign(names.size(), 0);
  for (std::size_t r = 0; r < idx.size(); ++r) {
    o.names.push_back(names[static_cast<std::size_t>(idx[r])]);
    o.rank_of[static_cast<std::size_t>(idx[r])] = static_cast<int>(r) + 1;
  }
  return o;
}

std::string Tau(double t) { return std::isnan(t) ? "undefined" : fmt::format("{:+.2f}", t); }

nlohmann::json JsonNumber(double v) { return std::isnan(v) ? nlohmann::json() : nlohmann::json(v); }

int RunExperiment(const ExperimentArgs& a) {
  const std::vector<std::string> kNames = {"paper_r1", "paper_r2", "paper_r3", "paper_r4", "paper_r5"};
  std::vector<std::string> paths;
  for (const auto& n : kNames) paths.push_back(a.specs_dir + "/" + n + ".rwd");
  auto specs = LoadSpecs(paths);
  if (!specs) return kExitFailure;
  if (a.train_seeds < 1 || a.train_seeds > 20 || a.tracks < 2 || a.tracks > 10000 || a.speeds.empty()) {
    std::fprintf(stderr, "error: need 1..20 training seeds, 2..10000 tracks and at least one speed\n");
    return kExitUsage;
  }
  const std::size_t n_rewards = specs->size();
  const auto n_seeds = static_cast<std::size_t>(a.train_seeds);
  const auto t_start = std::chrono::steady_clock::now();

  // --- DQN training: rewards × seeds, each run single-threaded, runs spread over cores.
  dqn::DqnConfig base;
  base.steps = a.dqn_steps;
  if (auto v = base.Validate(); !v) {
    std::fprintf(stderr, "error: %s\n", v.error().message.c_str());
    return kExitUsage;
  }
  std::vector<Result<dqn::TrainResult>> runs(n_rewards * n_seeds,
                                             MakeError(ErrorKind::kInternal, "not_run", "not run"));
  {
    ProgressBar bar(fmt::format("training {} agents", runs.size()));
    std::atomic<int> done{0};
    const auto on_progress = bar.Callback();
    ParallelFor(runs.size(), a.threads, [&](std::size_t i) {
      dqn::DqnConfig c = base;
      c.seed = i % n_seeds;
      runs[i] = dqn::Train((*specs)[i / n_seeds].reward, c);
      if (on_progress) on_progress(static_cast<double>(done.fetch_add(1) + 1) / static_cast<double>(runs.size()));
    });
  }
  double train_wall_sum = 0;
  std::int64_t train_steps = 0;
  nlohmann::json training_json = nlohmann::json::array();
  for (std::size_t i = 0; i < runs.size(); ++i) {
    if (!runs[i]) {
      std::fprintf(stderr, "error: training %s seed %zu: %s\n", kNames[i / n_seeds].c_str(), i % n_seeds,
                   runs[i].error().message.c_str());
      return kExitFailure;
    }
    train_wall_sum += runs[i]->wall_s;
    train_steps += runs[i]->env_steps;
    training_json.push_back({{"reward", kNames[i / n_seeds]},
                             {"seed", i % n_seeds},
                             {"episodes", runs[i]->episodes},
                             {"wall_s", runs[i]->wall_s},
                             {"steps_per_s", runs[i]->steps_per_s}});
  }
  const double train_elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();

  nlohmann::json per_speed = nlohmann::json::array();
  std::string md_tables;
  std::vector<std::string> summary_lines;
  double dqn_eval_wall = 0, mcts_wall = 0;
  std::int64_t dqn_eval_steps = 0, mcts_steps = 0;

  for (double speed : a.speeds) {
    sim::EvaluationPlan plan;
    plan.env.speed = speed;
    plan.seed0 = a.seed0;
    plan.tracks = a.tracks;
    plan.threads = a.threads;
    if (auto v = plan.env.Validate(); !v) {
      std::fprintf(stderr, "error: %s\n", v.error().message.c_str());
      return kExitUsage;
    }
    // --- DQN evaluation on the ranking's tracks.
    std::vector<DqnRow> dqn_rows(n_rewards);
    double speed_eval_wall = 0;
    std::int64_t speed_eval_steps = 0;
    {
      ProgressBar bar(fmt::format("evaluating agents at {} m/s", speed));
      const auto on_progress = bar.Callback();
      for (std::size_t r = 0; r < n_rewards; ++r) {
        DqnRow& row = dqn_rows[r];
        row.name = kNames[r];
        row.per_track.assign(static_cast<std::size_t>(a.tracks), 0.0);
        double success = 0, abs_d = 0, ret = 0;
        for (std::size_t s = 0; s < n_seeds; ++s) {
          auto net = std::make_shared<const dqn::Mlp>(runs[r * n_seeds + s]->network);
          auto stats = dqn::Evaluate(net, row.name, (*specs)[r].reward, plan);
          if (!stats) {
            std::fprintf(stderr, "error: %s\n", stats.error().message.c_str());
            return kExitFailure;
          }
          row.seed_means.push_back(stats->mean_steps);
          for (std::size_t t = 0; t < row.per_track.size(); ++t) {
            row.per_track[t] += stats->steps[t] / static_cast<double>(n_seeds);
          }
          success += stats->success_rate / static_cast<double>(n_seeds);
          abs_d += stats->mean_abs_d / static_cast<double>(n_seeds);
          ret += stats->mean_return / static_cast<double>(n_seeds);
          row.sim_steps += stats->sim_steps;
          row.wall_s += stats->wall_s;
          if (on_progress) on_progress(static_cast<double>(r * n_seeds + s + 1) / static_cast<double>(runs.size()));
        }
        row.mean_steps = Mean(row.per_track);
        row.ci95 = MeanCI95(row.per_track);
        row.median_steps = Median(row.per_track);
        row.success_rate = success;
        row.mean_abs_d = abs_d;
        row.mean_return = ret;
        speed_eval_wall += row.wall_s;
        speed_eval_steps += row.sim_steps;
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
    for (const LoadedSpec& s : *specs) candidates.push_back({s.name, s.reward});
    Result<mcts::RankReport> report = MakeError(ErrorKind::kInternal, "not_run", "not run");
    {
      ProgressBar bar(fmt::format("MCTS ranking at {} m/s", speed));
      RunControl control;
      control.on_progress = bar.Callback();
      report = mcts::Rank(candidates, rc, control, baselines::StandardReferences());
    }
    if (!report) {
      std::fprintf(stderr, "error: %s\n", report.error().message.c_str());
      return kExitFailure;
    }
    mcts_wall += report->wall_s;
    mcts_steps += report->sim_steps;
    dqn_eval_wall += speed_eval_wall;
    dqn_eval_steps += speed_eval_steps;

    // Align the MCTS rows with the candidate order.
    std::vector<const mcts::RankedRow*> mcts_rows(n_rewards, nullptr);
    for (const mcts::RankedRow& row : report->ranking) {
      for (std::size_t r = 0; r < n_rewards; ++r) {
        if (row.stats.name == kNames[r]) mcts_rows[r] = &row;
      }
    }
    std::vector<double> m_steps, m_d, d_steps, d_d;
    for (std::size_t r = 0; r < n_rewards; ++r) {
      RA_CHECK(mcts_rows[r] != nullptr);
      m_steps.push_back(mcts_rows[r]->stats.mean_steps);
      m_d.push_back(mcts_rows[r]->stats.mean_abs_d);
      d_steps.push_back(dqn_rows[r].mean_steps);
      d_d.push_back(dqn_rows[r].mean_abs_d);
    }
    const Order mcts_order = OrderBy(kNames, m_steps, m_d);
    const Order dqn_order = OrderBy(kNames, d_steps, d_d);
    const experiments::KendallTau tau_scores = experiments::Kendall(m_steps, d_steps);
    std::vector<double> mr, dr;  // negated ranks: larger is better, like the scores
    for (std::size_t r = 0; r < n_rewards; ++r) {
      mr.push_back(-mcts_order.rank_of[r]);
      dr.push_back(-dqn_order.rank_of[r]);
    }
    const experiments::KendallTau tau_ranks = experiments::Kendall(mr, dr);

    nlohmann::json rows = nlohmann::json::array();
    for (std::size_t r = 0; r < n_rewards; ++r) {
      const sim::PolicyStats& m = mcts_rows[r]->stats;
      const DqnRow& d = dqn_rows[r];
      rows.push_back({{"reward", kNames[r]},
                      {"mcts", {{"rank", mcts_order.rank_of[r]},
                                {"mean_steps", m.mean_steps},
                                {"ci95", {m.ci95.lo, m.ci95.hi}},
                                {"median_steps", m.median_steps},
                                {"success_rate", m.success_rate},
                                {"mean_abs_d", m.mean_abs_d},
                                {"mean_return", m.mean_return},
                                {"separated_from_next", mcts_rows[r]->separated_from_next},
                                {"sim_steps", m.sim_steps},
                                {"wall_s", m.wall_s}}},
                      {"dqn", {{"rank", dqn_order.rank_of[r]},
                               {"mean_steps", d.mean_steps},
                               {"ci95", {d.ci95.lo, d.ci95.hi}},
                               {"median_steps", d.median_steps},
                               {"success_rate", d.success_rate},
                               {"mean_abs_d", d.mean_abs_d},
                               {"mean_return", d.mean_return},
                               {"seed_mean_steps", d.seed_means},
                               {"sim_steps", d.sim_steps},
                               {"wall_s", d.wall_s}}}});
    }
    nlohmann::json refs = nlohmann::json::array();
    for (const auto& s : report->references) refs.push_back(sim::ToJson(s));
    per_speed.push_back({{"speed", speed},
                         {"mcts_order", mcts_order.names},
                         {"dqn_order", dqn_order.names},
                         {"kendall_tau_b_scores", JsonNumber(tau_scores.tau_b)},
                         {"kendall_tau_ranks", JsonNumber(tau_ranks.tau_b)},
                         {"concordant_pairs", tau_ranks.concordant},
                         {"discordant_pairs", tau_ranks.discordant},
                         {"rows", rows},
                         {"references", refs},
                         {"mcts_wall_s", report->wall_s},
                         {"mcts_sim_steps", report->sim_steps},
                         {"dqn_eval_wall_s", speed_eval_wall},
                         {"dqn_eval_sim_steps", speed_eval_steps}});

    std::string t = fmt::format("\n## Speed {} m/s{}\n\n", speed,
                                speed == 10.0 ? " (training speed)" : " (agents trained at 10 m/s)");
    t += "| order | MCTS | DQN |\n|---|---|---|\n";
    for (std::size_t k = 0; k < n_rewards; ++k) {
      t += fmt::format("| {} | {} | {} |\n", k + 1, mcts_order.names[k], dqn_order.names[k]);
    }
    t += fmt::format("\nKendall τ-b between the MCTS and DQN mean steps: **{}**; between the two "
                     "strict orders (ties broken by mean |d|): **{}** ({} concordant, {} discordant "
                     "pairs of 10).\n\n",
                     Tau(tau_scores.tau_b), Tau(tau_ranks.tau_b), tau_ranks.concordant,
                     tau_ranks.discordant);
    t += "| reward | MCTS rank | MCTS mean steps [95% CI] | MCTS success | MCTS vs next | DQN rank | "
         "DQN mean steps [95% CI] | DQN per-seed means | DQN success | MCTS mean \\|d\\| | DQN mean \\|d\\| |\n"
         "|---|---|---|---|---|---|---|---|---|---|---|\n";
    for (std::size_t r = 0; r < n_rewards; ++r) {
      const sim::PolicyStats& m = mcts_rows[r]->stats;
      const DqnRow& d = dqn_rows[r];
      std::string seeds;
      for (double v : d.seed_means) seeds += fmt::format("{}{:.0f}", seeds.empty() ? "" : " / ", v);
      const bool last = mcts_rows[r]->rank == static_cast<int>(n_rewards);
      t += fmt::format("| {} | {} | {:.1f} [{:.1f}, {:.1f}] | {:.0f}% | {} | {} | {:.1f} [{:.1f}, {:.1f}] | {} | {:.0f}% | {:.3f} | {:.3f} |\n",
                       kNames[r], mcts_order.rank_of[r], m.mean_steps, m.ci95.lo, m.ci95.hi,
                       100 * m.success_rate,
                       last ? "—" : (mcts_rows[r]->separated_from_next ? "separated" : "not separated"),
                       dqn_order.rank_of[r], d.mean_steps, d.ci95.lo, d.ci95.hi, seeds,
                       100 * d.success_rate, m.mean_abs_d, d.mean_abs_d);
    }
    if (!report->references.empty()) {
      t += "\nReferences on the same tracks:";
      for (const auto& s : report->references) t += fmt::format(" {} {:.1f} steps;", s.name, s.mean_steps);
      t += "\n";
    }
    t += fmt::format("\nCompute at this speed: MCTS {:.1f} s wall, {} simulator steps; DQN evaluation "
                     "{:.1f} s wall, {} simulator steps.\n",
                     report->wall_s, report->sim_steps, speed_eval_wall, speed_eval_steps);
    md_tables += t;
    summary_lines.push_back(fmt::format("{} m/s: τ-b {} (scores), {} (orders)", speed,
                                        Tau(tau_scores.tau_b), Tau(tau_ranks.tau_b)));
  }
  const double total_wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();

  nlohmann::json config = {{"command", a.command_line},
                           {"specs", paths},
                           {"tracks", a.tracks},
                           {"seed0", a.seed0},
                           {"speeds", a.speeds},
                           {"train_seeds", a.train_seeds},
                           {"dqn", dqn::ToJson(base)},
                           {"mcts", mcts::ToJson(mcts::MctsConfig{.iterations = a.iterations})},
                           {"threads", a.threads == 0 ? DefaultThreads() : a.threads}};
  nlohmann::json compute = {{"dqn_training_wall_s_elapsed", train_elapsed},
                            {"dqn_training_wall_s_summed", train_wall_sum},
                            {"dqn_training_sim_steps", train_steps},
                            {"dqn_evaluation_wall_s", dqn_eval_wall},
                            {"dqn_evaluation_sim_steps", dqn_eval_steps},
                            {"mcts_wall_s", mcts_wall},
                            {"mcts_sim_steps", mcts_steps},
                            {"total_wall_s", total_wall}};
  const nlohmann::json results = {{"config", config},
                                  {"compute", compute},
                                  {"training", training_json},
                                  {"speeds", per_speed}};

  std::string md = "# Ranking agreement: MCTS vs trained DQN agents\n\n";
  md += "Generated by `rewardaudit experiment ranking-agreement` (cli/cmd_experiment.cc); "
        "every number below is in results.json.\n\n";
  md += fmt::format("Command: `{}`\n\n", a.command_line);
  md += fmt::format("- Rewards: the five paper specs in `{}` (paper_r1 … paper_r5).\n", a.specs_dir);
  md += fmt::format("- Evaluation tracks: seeds {} … {} ({} tracks), shared by MCTS and DQN; "
                    "default environment otherwise.\n",
                    a.seed0, a.seed0 + static_cast<std::uint64_t>(a.tracks) - 1, a.tracks);
  md += fmt::format("- DQN: SPEC defaults (10-64-64-3, lr 5e-4, γ 0.99, replay 100k, batch 64, "
                    "target sync 1000, ε 1→0.05 over 40 %), {} steps, training seeds 0 … {} per "
                    "reward, trained at 10 m/s on training tracks disjoint from the evaluation "
                    "seeds; a reward's DQN score is the per-track mean over its {} agents.\n",
                    a.dqn_steps, a.train_seeds - 1, a.train_seeds);
  md += fmt::format("- MCTS: SPEC defaults ({} iterations per decision, c 0.7071, rollout depth 30, "
                    "γ 0.99, no normalisation).\n", a.iterations);
  md += "- Both orders: by mean steps before leaving the lane, ties by mean |d|. τ-b on the mean "
        "steps counts tied scores as ties; the strict-order τ breaks them by |d|.\n";
  md += "\n## Summary\n\n";
  for (const auto& l : summary_lines) md += "- " + l + "\n";
  md += md_tables;
  md += "\n## Compute\n\n| side | wall s | simulator steps |\n|---|---|---|\n";
  md += fmt::format("| DQN training ({} runs; elapsed / summed over runs) | {:.1f} / {:.1f} | {} |\n",
                    runs.size(), train_elapsed, train_wall_sum, train_steps);
  md += fmt::format("| DQN evaluation (all speeds) | {:.1f} | {} |\n", dqn_eval_wall, dqn_eval_steps);
  md += fmt::format("| MCTS ranking (all speeds, references included) | {:.1f} | {} |\n", mcts_wall, mcts_steps);
  md += fmt::format("\nTotal wall time {:.1f} s on {} threads.\n", total_wall,
                    a.threads == 0 ? DefaultThreads() : a.threads);

  std::error_code ec;
  std::filesystem::create_directories(a.out_dir, ec);
  if (auto w = WriteFile(a.out_dir + "/results.json", results.dump(2) + "\n"); !w) {
    std::fprintf(stderr, "error: %s\n", w.error().message.c_str());
    return kExitFailure;
  }
  if (auto w = WriteFile(a.out_dir + "/results.md", md); !w) {
    std::fprintf(stderr, "error: %s\n", w.error().message.c_str());
    return kExitFailure;
  }
  std::printf("%s", md.c_str());
  return kExitOk;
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
  ra->add_option("--speeds", a->speeds, "Evaluation speeds, m/s (comma-separated)")->delimiter(',');
  ra->add_option("--iterations", a->iterations, "MCTS iterations per decision");
  ra->add_option("--threads", a->threads, "Threads (0 = all cores)");
  ra->callback([a, &ctx, ra] {
    a->command_line = "rewardaudit experiment ranking-agreement";
    for (const CLI::Option* o : ra->get_options()) {
      if (o->count() == 0 || o->get_name() == "--help") continue;
      a->command_line += " " + o->get_name();
      for (const std::string& r : o->results()) a->command_line += " " + r;
    }
    ctx.exit_code = RunExperiment(*a);
  });
});


}  // namespace
}  // namespace ra::cli
