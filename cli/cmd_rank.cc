// `rewardaudit rank FILE...`: order reward candidates with MCTS on shared seeded tracks.
#include <charconv>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "baselines/reference_policies.h"
#include "cli/cli_io.h"
#include "common/cpu_time.h"
#include "cli/command_registry.h"
#include "cli/env_options.h"
#include "cli/progress_bar.h"
#include "cli/rank_learnability.h"
#include "cli/rank_mpc.h"
#include "cli/spec_files.h"
#include "learnability/rank_axis.h"
#include "mcts/ladder.h"
#include "mcts/mcts_policy.h"
#include "mcts/rank.h"
#include "plots/svg_files.h"
#include "sim/episode.h"

namespace ra::cli {
namespace {

struct RankArgs {
  std::vector<std::string> files;
  mcts::RankConfig config;
  EnvOptions env;
  std::optional<std::int64_t> budget_steps;
  std::string rollout = "random";
  std::optional<std::string> decision_budget;  // fixed | adaptive
  bool fixed_budget = false;                   // --fixed-budget: the paper's K per decision
  std::string ladder;  // AXIS=L1,L2,...
  bool no_references = false;
  bool json = false;
  std::optional<std::uint64_t> trace_seed;
  std::string trace_path;
  std::vector<std::string> tree_at;  // STEP FILE.json
  std::string svg_dir;
  int tree_step = -1;  // parsed from tree_at[0]
  bool mpc = false;
  bool learnability = false;
  learnability::LearnabilityConfig learn;
};

// References are scored by no candidate's reward, so their return column is "-".
std::string TableRow(const sim::PolicyStats& s, const std::string& rank, const std::string& sep,
                     bool scored = true) {
  const std::string ret = scored ? fmt::format("{:.2f}", s.mean_return) : "-";
  return fmt::format("{:>4}  {:<18} {:>8.1f}  [{:>7.1f}, {:>7.1f}] {:>7.1f} {:>7.0f}%  {:>7.3f} {:>8.4f} {:>10}  {}\n",
                     rank, s.name.substr(0, 18), s.mean_steps, s.ci95.lo, s.ci95.hi, s.median_steps,
                     100 * s.success_rate, s.mean_abs_d, s.mean_abs_psi, ret, sep);
}

std::string LevelLabel(const mcts::LadderConfig& ladder, double level) {
  return ladder.axis == mcts::LadderAxis::kIterations ? fmt::format("{}", static_cast<int>(level))
                                                       : fmt::format("{:g}", level);
}

// Mean steps per candidate and level, the area with its CI, the hardest level passed.
void PrintLadder(const mcts::LadderReport& ladder) {
  const mcts::LadderConfig& c = ladder.config;
  std::string head = fmt::format("ladder over {} (mean steps per level; area = mean normalised steps over the levels)\n",
                                 mcts::AxisName(c.axis));
  head += fmt::format("{:>4}  {:<18}", "rank", "candidate");
  for (double level : c.levels) head += fmt::format(" {:>8}", LevelLabel(c, level));
  head += fmt::format("  {:>6} {:>16}  {:>8}  {}\n", "area", "95% CI", "passes", "vs next");
  std::printf("%s", head.c_str());
  for (std::size_t i = 0; i < ladder.candidates.size(); ++i) {
    const mcts::LadderCandidate& cand = ladder.candidates[i];
    std::string line = fmt::format("{:>4}  {:<18}", i + 1, cand.name.substr(0, 18));
    for (const auto& row : cand.levels) {
      line += row ? fmt::format(" {:>8.1f}", row->stats.mean_steps) : fmt::format(" {:>8}", "skipped");
    }
    const std::string passes = cand.hardest_passed ? LevelLabel(c, *cand.hardest_passed) : "none";
    const std::string sep = i + 1 == ladder.candidates.size() ? ""
                            : ladder.separated_from_next[i] ? "separated"
                                                            : "NOT separated";
    line += fmt::format("  {:>6.3f}{} [{:.3f}, {:.3f}]  {:>8}  {}\n", cand.auc, cand.auc_is_upper_bound ? "*" : " ",
                        cand.auc_ci95.lo, cand.auc_ci95.hi, passes, sep);
    std::printf("%s", line.c_str());
  }
  std::printf("%s", fmt::format("{} of {} candidate episodes of the full grid run{}\n", ladder.episodes_run,
                                ladder.episodes_full_grid,
                                ladder.episodes_run < ladder.episodes_full_grid
                                    ? " (* = stopped after a clear failure: area is an upper bound)"
                                    : "")
                        .c_str());
}

void PrintMpc(const nlohmann::json& report_json) {
  if (!report_json.contains("mpc_reference")) return;
  std::printf("MPC upper bound (full-episode optimum per track, relaxed steering):\n");
  for (const auto& row : report_json["ranking"]) {
    if (!row.contains("mpc")) continue;
    const auto& m = row["mpc"];
    auto num = [&](const char* key) {
      return m.contains(key) && m[key].is_number() ? fmt::format("{:.3f}", m[key].get<double>()) : std::string("n/a");
    };
    std::printf("%s", fmt::format("  {:<18} reference return {:>10}  fraction {:>6}  bound violations {}\n",
                                  row["name"].get<std::string>().substr(0, 18), num("reference_mean_return"),
                                  num("fraction"), m.value("bound_violations", 0))
                          .c_str());
  }
}

// What the ranking itself cost, measured around mcts::Rank (traces, SVGs and the MPC
// bound come after and are not included).
struct Timing {
  double wall_s = 0;
  double cpu_s = 0;  // process CPU time, all threads
};

void PrintTable(const mcts::RankReport& report, const Timing& timing) {
  std::printf("%s", fmt::format("{:>4}  {:<18} {:>8}  {:>18} {:>7} {:>8}  {:>7} {:>8} {:>10}  {}\n",
                                "rank", "candidate", "steps", "95% CI", "median", "success",
                                "mean|d|", "mean|psi|", "return", "vs next")
                        .c_str());
  for (const mcts::RankedRow& row : report.ranking) {
    const bool last = row.rank == static_cast<int>(report.ranking.size());
    const std::string sep = last                            ? ""
                            : row.separated_from_next       ? "separated"
                            : row.abs_d_separated_from_next ? "NOT separated (|d| is)"
                                                            : "NOT separated";
    std::printf("%s", TableRow(row.stats, std::to_string(row.rank), sep).c_str());
  }
  if (!report.references.empty()) {
    std::printf("references (same tracks, not ranked):\n");
    for (const sim::PolicyStats& s : report.references) {
      std::printf("%s", TableRow(s, "-", "", /*scored=*/false).c_str());
    }
  }
  if (!report.failed.empty()) {
    std::printf("not ranked (the planner cannot use a reward that is not finite):\n");
    for (const mcts::FailedCandidate& f : report.failed) {
      std::printf("%s", fmt::format("   -  {:<18} FAILED non_finite_reward: {}\n", f.name.substr(0, 18),
                                    mcts::ToJson(f.error, f.track_seed)["message"].get<std::string>())
                            .c_str());
    }
  }
  const auto& a = report.adaptive;
  std::printf("%s", fmt::format("{} tracks from seed {}, ranking {:.1f} s wall ({:.1f} CPU-s), "
                                "{} simulator steps\n",
                                report.config.tracks, report.config.seed0, timing.wall_s,
                                timing.cpu_s, report.sim_steps)
                        .c_str());
  const mcts::PlanningSummary& p = report.planning;
  if (p.iterations_fixed > 0) {
    std::printf("%s", fmt::format("planning ({} budget per decision): {} search iterations of {} fixed-K ({:.1f}%)\n",
                                  p.decision_budget, p.iterations, p.iterations_fixed,
                                  100.0 * static_cast<double>(p.iterations) / static_cast<double>(p.iterations_fixed))
                          .c_str());
  }
  if (a.enabled) {
    std::printf("%s", fmt::format("adaptive: {} of {} candidate episodes run ({} saved), "
                                  "family-wise confidence {:.0f}%\n",
                                  a.episodes_run, a.episodes_planned,
                                  a.episodes_planned - a.episodes_run, 100 * a.confidence)
                          .c_str());
  }
  if (a.verified) {
    std::string fixed;
    for (const std::string& n : a.fixed_order) fixed += (fixed.empty() ? "" : " > ") + n;
    std::printf("%s", fmt::format("verify: fixed-N order {} ({}); candidate simulator steps {} "
                                  "adaptive vs {} fixed-N ({:.1f}%)\n",
                                  fixed, a.order_equals_fixed ? "same order" : "DIFFERENT order",
                                  a.sim_steps_run, a.sim_steps_fixed,
                                  a.sim_steps_fixed > 0 ? 100.0 * static_cast<double>(a.sim_steps_run) /
                                                              static_cast<double>(a.sim_steps_fixed)
                                                        : 0.0)
                          .c_str());
  }
}

// Every candidate re-run on one seed with its trace (and, if asked, one decision's tree):
// the episodes are deterministic, so these are the ranking's own episodes on that seed.
struct SeedRun {
  std::string name;
  sim::EpisodeResult episode;
  nlohmann::json tree;
};

std::vector<SeedRun> RunTraceSeed(const RankArgs& args, const std::vector<LoadedSpec>& specs,
                                  std::uint64_t seed) {
  const int capture_at = args.tree_step;
  std::vector<SeedRun> runs;
  for (const LoadedSpec& spec : specs) {
    sim::LaneEnv env = sim::LaneEnv::ForSeed(seed, args.config.env, spec.reward);
    mcts::MctsPolicy policy(args.config.mcts, capture_at);
    SeedRun run{spec.name, sim::RunEpisode(env, policy, {.record_trace = true}), nlohmann::json()};
    if (policy.captured_tree()) run.tree = *policy.captured_tree();
    runs.push_back(std::move(run));
  }
  return runs;
}

Status WriteTraceFiles(const RankArgs& args, const std::vector<SeedRun>& runs, std::uint64_t seed) {
  if (!args.trace_path.empty()) {
    std::string csv = "candidate,t,x,y,s,d,psi,delta,action,reward\n";
    for (const SeedRun& run : runs) {
      const std::string rows = sim::TraceToCsv(run.episode.trace);
      std::size_t pos = rows.find('\n') + 1;  // skip the header
      while (pos < rows.size()) {
        const std::size_t end = rows.find('\n', pos);
        csv += run.name + "," + rows.substr(pos, end - pos) + "\n";
        pos = end + 1;
      }
    }
    if (auto w = WriteFile(args.trace_path, csv); !w) return w;
  }
  if (!args.tree_at.empty()) {
    nlohmann::json trees = {{"seed", seed},
                            {"step", args.tree_step},
                            {"candidates", nlohmann::json::array()}};
    for (const SeedRun& run : runs) trees["candidates"].push_back({{"name", run.name}, {"tree", run.tree}});
    if (auto w = WriteFile(args.tree_at[1], trees.dump()); !w) return w;
  }
  return {};
}

// ranking.svg, trajectories.svg (trace seed, candidates in rank order) and, with
// --tree-at, tree.svg of the best candidate's decision.
Status WriteSvgs(const RankArgs& args, const mcts::RankReport& report,
                 const nlohmann::json& report_json, const std::vector<SeedRun>& runs,
                 std::uint64_t seed) {
  const sim::Track track = sim::Track::Generate(seed, args.config.env);
  plots::RankPictures pictures;
  pictures.track = &track;
  pictures.trajectories.seed = seed;
  pictures.trajectories.lane_half_width = args.config.env.lane_half_width;
  for (const mcts::RankedRow& row : report.ranking) {
    for (const SeedRun& run : runs) {
      if (run.name == row.stats.name) {
        pictures.trajectories.paths.push_back(plots::PathFromTrace(run.name, run.episode.trace));
      }
    }
  }
  const SeedRun* best = nullptr;
  for (const SeedRun& run : runs) {
    if (run.name == report.ranking.front().stats.name) best = &run;
  }
  if (best != nullptr && !best->tree.is_null()) {
    pictures.tree = &best->tree;
    pictures.tree_caption = best->name + " · seed " + std::to_string(seed);
  }
  return plots::WriteRankSvgs(args.svg_dir, report_json, pictures);
}

int RunRank(RankArgs& args) {
  auto env = args.env.Resolve();
  if (!env) {
    std::fprintf(stderr, "error: %s\n", env.error().message.c_str());
    return kExitUsage;
  }
  args.config.env = *env;
  args.config.references = !args.no_references;
  if (args.config.adaptive_verify) args.config.adaptive = true;
  if (auto rollout = mcts::RolloutFromName(args.rollout); rollout) {
    args.config.mcts.rollout = *rollout;
  } else {
    std::fprintf(stderr, "error: --rollout %s\n", rollout.error().message.c_str());
    return kExitUsage;
  }
  if (!args.ladder.empty()) {
    auto ladder = mcts::ParseLadder(args.ladder);
    if (!ladder) {
      std::fprintf(stderr, "error: --ladder: %s: %s\n", ladder.error().field.c_str(), ladder.error().message.c_str());
      return kExitUsage;
    }
    args.config.ladder = *ladder;
  }
  if (args.decision_budget) {
    if (*args.decision_budget == "fixed") {
      args.config.mcts.decision_budget = mcts::DecisionBudget::kFixed;
    } else if (*args.decision_budget == "adaptive") {
      args.config.mcts.decision_budget = mcts::DecisionBudget::kAdaptive;
    } else {
      std::fprintf(stderr, "error: --decision-budget must be fixed or adaptive, got \"%s\"\n",
                   args.decision_budget->c_str());
      return kExitUsage;
    }
  }
  if (args.fixed_budget) args.config.mcts.decision_budget = mcts::DecisionBudget::kFixed;
  if (args.budget_steps) {
    args.config.mcts.budget = mcts::BudgetKind::kSimSteps;
    args.config.mcts.sim_steps = *args.budget_steps;
    // A steps budget has no K to stop before (as in a job's JSON: mcts/mcts_config.cc).
    if (!args.decision_budget && !args.fixed_budget) args.config.mcts.decision_budget = mcts::DecisionBudget::kFixed;
  }
  if (auto v = args.config.Validate(); !v) {
    std::fprintf(stderr, "error: %s\n", v.error().message.c_str());
    return kExitUsage;
  }
  if (auto v = args.learn.Validate(); args.learnability && !v) {
    std::fprintf(stderr, "error: %s\n", v.error().message.c_str());
    return kExitUsage;
  }
  if (!args.tree_at.empty()) {
    const std::string& step = args.tree_at[0];
    const auto [end, ec] = std::from_chars(step.data(), step.data() + step.size(), args.tree_step);
    if (args.tree_at.size() != 2 || ec != std::errc() || end != step.data() + step.size() ||
        args.tree_step < 0) {
      std::fprintf(stderr, "error: --tree-at takes STEP FILE.json with STEP a step index >= 0\n");
      return kExitUsage;
    }
  }
  auto specs = LoadSpecs(args.files);
  if (!specs) return kExitFailure;
  std::vector<mcts::Candidate> candidates;
  for (const LoadedSpec& s : *specs) candidates.push_back({s.name, s.reward});

  ProgressBar bar("ranking");
  RunControl control;
  control.on_progress = bar.Callback();
  const double cpu0 = ProcessCpuSeconds();
  auto report = mcts::Rank(candidates, args.config, control, baselines::StandardReferences());
  const Timing timing{report ? report->wall_s : 0.0, ProcessCpuSeconds() - cpu0};
  if (!report) {
    std::fprintf(stderr, "error: %s\n", report.error().message.c_str());
    return report.error().kind == ErrorKind::kInvalidArgument ? kExitUsage : kExitFailure;
  }
  nlohmann::json report_json = mcts::ToJson(*report);
  if (args.mpc) {
    std::vector<baselines::ReferenceCandidate> refs;
    baselines::ReferenceOptions options;
    for (const LoadedSpec& spec : *specs) {
      // The reference needs the spec compiled with the MPC's smoothing of abs/min/max.
      auto smoothed = reward::Compile(spec.reward->Source(), {},
                                      reward::CompileOptions{options.config.smooth_epsilon});
      if (!smoothed) {
        std::fprintf(stderr, "%s\n", FormatSpecError(spec.path, smoothed.error()).c_str());
        return kExitFailure;
      }
      refs.push_back({spec.name, std::make_shared<const reward::CompiledReward>(std::move(*smoothed))});
    }
    ProgressBar mpc_bar("mpc reference");
    RunControl mpc_control;
    mpc_control.on_progress = mpc_bar.Callback();
    if (auto st = AttachMpcReference(report_json, *report, refs, options, mpc_control); !st) {
      std::fprintf(stderr, "error: %s\n", st.error().message.c_str());
      return kExitFailure;
    }
  }
  if (args.learnability) {
    std::vector<learnability::LearnabilityCandidate> learn_candidates;
    for (const LoadedSpec& spec : *specs) learn_candidates.push_back({spec.name, spec.reward});
    if (auto st = learnability::AttachLearnability(report_json, *report, learn_candidates, args.learn); !st) {
      std::fprintf(stderr, "error: %s\n", st.error().message.c_str());
      return st.error().kind == ErrorKind::kInvalidArgument ? kExitUsage : kExitFailure;
    }
  }
  if (args.trace_seed || !args.trace_path.empty() || !args.tree_at.empty() || !args.svg_dir.empty()) {
    const std::uint64_t seed = args.trace_seed.value_or(args.config.seed0);
    const std::vector<SeedRun> runs = RunTraceSeed(args, *specs, seed);
    Status written = WriteTraceFiles(args, runs, seed);
    if (written && !args.svg_dir.empty()) written = WriteSvgs(args, *report, report_json, runs, seed);
    if (!written) {
      std::fprintf(stderr, "error: %s\n", written.error().message.c_str());
      return kExitFailure;
    }
  }
  if (args.json) {
    std::printf("%s\n", report_json.dump(2).c_str());
  } else {
    if (report->ladder) {
      std::printf("easiest level's ranking:\n");
    }
    // With the second axis beside it, say which question each table answers.
    if (args.learnability) {
      std::printf("planner: what a perfect-model search reaches under each reward (steps before leaving the lane)\n");
    }
    PrintTable(*report, timing);
    if (report->ladder) PrintLadder(*report->ladder);
    PrintMpc(report_json);
    PrintLearnability(report_json);
  }
  for (const mcts::FailedCandidate& f : report->failed) {
    std::fprintf(stderr, "error: %s: %s\n", f.name.c_str(),
                 mcts::ToJson(f.error, f.track_seed)["message"].get<std::string>().c_str());
  }
  return report->failed.empty() ? kExitOk : kExitFailure;
}

CommandRegistrar rank_command("rank", [](CLI::App& app, CliContext& ctx) {
  auto a = std::make_shared<RankArgs>();
  CLI::App* sub = app.add_subcommand("rank", "Rank reward candidates with MCTS on seeded tracks");
  sub->add_option("files", a->files, "Reward spec files (.rwd); '-' reads stdin")->required();
  sub->add_option("--tracks", a->config.tracks, "Number of evaluation tracks N");
  sub->add_option("--seed", a->config.seed0, "First evaluation track seed s0");
  sub->add_option("--iterations", a->config.mcts.iterations, "MCTS iterations per decision K");
  sub->add_option("--budget-steps", a->budget_steps, "Per-decision budget in simulator steps instead");
  sub->add_option("--decision-budget", a->decision_budget,
                  "adaptive (default): stop a decision once its action is clear; fixed: K iterations every decision (the paper's)");
  sub->add_flag("--fixed-budget", a->fixed_budget, "The paper's fixed K per decision (= --decision-budget fixed)");
  sub->add_option("--min-iterations", a->config.mcts.min_iterations,
                  "Adaptive budget: no decision stops before this many iterations");
  sub->add_option("--stable-iterations", a->config.mcts.stable_iterations,
                  "Adaptive budget: stop once the most visited action has not changed for this many iterations");
  sub->add_option("--stop-confidence", a->config.mcts.stop_confidence,
                  "Adaptive budget: confidence of the separation and indifference tests (0.5-1)");
  sub->add_option("--indifference", a->config.mcts.indifference,
                  "Adaptive budget: stop once no rival leads by this share of the tree's value range (0 = off)");
  sub->add_option("--depth", a->config.mcts.depth, "Planning horizon H: tree depth + rollout, steps");
  sub->add_flag("--reuse", a->config.mcts.reuse, "Keep the played subtree for the next decision");
  sub->add_option("--rollout", a->rollout, "Rollout policy: random (default), hold, pure_pursuit, greedy");
  sub->add_option("--ladder", a->ladder,
                  "AXIS=L1,L2,...: rank at every level (speed=10,30,50; iterations=5,20,200; "
                  "lane_half_width=1.5,1,0.5)");
  sub->add_option("--c", a->config.mcts.c, "Exploration constant c");
  sub->add_option("--gamma", a->config.mcts.gamma, "Discount factor");
  sub->add_option("--rollout-seed", a->config.mcts.seed, "Seed of the rollout RNG");
  sub->add_flag("--normalize,!--no-normalize", a->config.mcts.normalize,
                "Rescale returns by the tree's min/max (default; --no-normalize is the paper's setting)");
  sub->add_flag("--adaptive", a->config.adaptive, "Stop spending episodes on settled candidates");
  sub->add_flag("--adaptive-verify", a->config.adaptive_verify,
                "With --adaptive: also run the skipped episodes and compare with the fixed-N order");
  sub->add_option("--threads", a->config.threads, "Worker threads (0 = all cores)");
  sub->add_flag("--no-references", a->no_references, "Skip the hold / pure-pursuit rows");
  a->env.Add(*sub);
  sub->add_option("--trace-seed", a->trace_seed, "Seed whose trajectories --trace writes");
  sub->add_option("--trace", a->trace_path, "CSV of every candidate's trajectory on the trace seed");
  sub->add_option("--tree-at", a->tree_at, "STEP FILE.json: search trees at that decision")->expected(2);
  sub->add_flag("--mpc", a->mpc, "Solve the Ipopt MPC upper bound on every track and attach it");
  sub->add_option("--svg", a->svg_dir, "Write ranking.svg, trajectories.svg (and tree.svg; ladder.svg with --ladder) here");
  sub->add_flag("--learnability", a->learnability,
                "Also measure each candidate's learnability (effective horizon) and predict the learner order");
  sub->add_option("--learnability-tracks", a->learn.tracks, "Learnability: the ranking's first tracks measured");
  sub->add_option("--learnability-rollouts", a->learn.rollouts, "Learnability: random rollouts m per lookahead leaf");
  sub->add_option("--learnability-max-k", a->learn.max_k, "Learnability: deepest lookahead (1, 2, 4, 8)");
  sub->add_flag("--json", a->json, "Machine-readable output");
  sub->callback([a, &ctx] { ctx.exit_code = RunRank(*a); });
});

}  // namespace
}  // namespace ra::cli
