// `rewardaudit rank FILE...`: order reward candidates with MCTS on shared seeded tracks.
#include <cstdio>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "baselines/reference_policies.h"
#include "cli/cli_io.h"
#include "cli/command_registry.h"
#include "cli/env_options.h"
#include "cli/progress_bar.h"
#include "cli/spec_files.h"
#include "mcts/mcts_policy.h"
#include "mcts/rank.h"
#include "sim/episode.h"

namespace ra::cli {
namespace {

struct RankArgs {
  std::vector<std::string> files;
  mcts::RankConfig config;
  EnvOptions env;
  std::optional<std::int64_t> budget_steps;
  bool no_references = false;
  bool json = false;
  std::optional<std::uint64_t> trace_seed;
  std::string trace_path;
  std::vector<std::string> tree_at;  // STEP FILE.json
};

std::string TableRow(const sim::PolicyStats& s, const std::string& rank, const std::string& sep) {
  return fmt::format("{:>4}  {:<18} {:>8.1f}  [{:>7.1f}, {:>7.1f}] {:>7.1f} {:>7.0f}%  {:>7.3f} {:>8.4f} {:>10.2f}  {}\n",
                     rank, s.name.substr(0, 18), s.mean_steps, s.ci95.lo, s.ci95.hi, s.median_steps,
                     100 * s.success_rate, s.mean_abs_d, s.mean_abs_psi, s.mean_return, sep);
}

void PrintTable(const mcts::RankReport& report) {
  std::printf("%s", fmt::format("{:>4}  {:<18} {:>8}  {:>18} {:>7} {:>8}  {:>7} {:>8} {:>10}  {}\n",
                                "rank", "candidate", "steps", "95% CI", "median", "success",
                                "mean|d|", "mean|psi|", "return", "vs next")
                        .c_str());
  for (const mcts::RankedRow& row : report.ranking) {
    const bool last = row.rank == static_cast<int>(report.ranking.size());
    const std::string sep = last ? "" : row.separated_from_next ? "separated" : "NOT separated";
    std::printf("%s", TableRow(row.stats, std::to_string(row.rank), sep).c_str());
  }
  if (!report.references.empty()) {
    std::printf("references (same tracks, not ranked):\n");
    for (const sim::PolicyStats& s : report.references) {
      std::printf("%s", TableRow(s, "-", "").c_str());
    }
  }
  const auto& a = report.adaptive;
  std::printf("%s", fmt::format("{} tracks from seed {}, {:.1f} s wall, {} simulator steps\n",
                                report.config.tracks, report.config.seed0, report.wall_s,
                                report.sim_steps)
                        .c_str());
  if (a.enabled) {
    std::printf("%s", fmt::format("adaptive: {} of {} candidate episodes run ({} saved), "
                                  "family-wise confidence {:.0f}%\n",
                                  a.episodes_run, a.episodes_planned,
                                  a.episodes_planned - a.episodes_run, 100 * a.confidence)
                          .c_str());
  }
}

// Re-runs each candidate on one seed with traces (and, if asked, the tree of one step).
int WriteTraces(const RankArgs& args, const std::vector<LoadedSpec>& specs) {
  const std::uint64_t seed = args.trace_seed.value_or(args.config.seed0);
  const int capture_at = args.tree_at.empty() ? -1 : std::stoi(args.tree_at[0]);
  std::string csv = "candidate,t,x,y,s,d,psi,delta,action,reward\n";
  nlohmann::json trees = {{"seed", seed}, {"step", capture_at}, {"candidates", nlohmann::json::array()}};
  for (const LoadedSpec& spec : specs) {
    sim::LaneEnv env = sim::LaneEnv::ForSeed(seed, args.config.env, spec.reward);
    mcts::MctsPolicy policy(args.config.mcts, capture_at);
    const sim::EpisodeResult r = sim::RunEpisode(env, policy, {.record_trace = true});
    const std::string rows = sim::TraceToCsv(r.trace);
    std::size_t pos = rows.find('\n') + 1;  // skip the header
    while (pos < rows.size()) {
      const std::size_t end = rows.find('\n', pos);
      csv += spec.name + "," + rows.substr(pos, end - pos) + "\n";
      pos = end + 1;
    }
    nlohmann::json tree = policy.captured_tree().value_or(nlohmann::json());
    trees["candidates"].push_back({{"name", spec.name}, {"tree", tree}});
  }
  if (!args.trace_path.empty()) {
    if (auto w = WriteFile(args.trace_path, csv); !w) {
      std::fprintf(stderr, "error: %s\n", w.error().message.c_str());
      return kExitFailure;
    }
  }
  if (!args.tree_at.empty()) {
    if (auto w = WriteFile(args.tree_at[1], trees.dump()); !w) {
      std::fprintf(stderr, "error: %s\n", w.error().message.c_str());
      return kExitFailure;
    }
  }
  return kExitOk;
}

int RunRank(RankArgs& args) {
  auto env = args.env.Resolve();
  if (!env) {
    std::fprintf(stderr, "error: %s\n", env.error().message.c_str());
    return kExitUsage;
  }
  args.config.env = *env;
  args.config.references = !args.no_references;
  if (args.budget_steps) {
    args.config.mcts.budget = mcts::BudgetKind::kSimSteps;
    args.config.mcts.sim_steps = *args.budget_steps;
  }
  if (auto v = args.config.Validate(); !v) {
    std::fprintf(stderr, "error: %s\n", v.error().message.c_str());
    return kExitUsage;
  }
  if (!args.tree_at.empty() && args.tree_at.size() != 2) {
    std::fprintf(stderr, "error: --tree-at takes STEP FILE.json\n");
    return kExitUsage;
  }
  auto specs = LoadSpecs(args.files);
  if (!specs) return kExitFailure;
  std::vector<mcts::Candidate> candidates;
  for (const LoadedSpec& s : *specs) candidates.push_back({s.name, s.reward});

  ProgressBar bar("ranking");
  RunControl control;
  control.on_progress = bar.Callback();
  auto report = mcts::Rank(candidates, args.config, control, baselines::StandardReferences());
  if (!report) {
    std::fprintf(stderr, "error: %s\n", report.error().message.c_str());
    return report.error().kind == ErrorKind::kInvalidArgument ? kExitUsage : kExitFailure;
  }
  if (args.trace_seed || !args.trace_path.empty() || !args.tree_at.empty()) {
    if (int rc = WriteTraces(args, *specs); rc != kExitOk) return rc;
  }
  if (args.json) {
    std::printf("%s\n", mcts::ToJson(*report).dump(2).c_str());
  } else {
    PrintTable(*report);
  }
  return kExitOk;
}

CommandRegistrar reg("rank", [](CLI::App& app, CliContext& ctx) {
  auto a = std::make_shared<RankArgs>();
  CLI::App* sub = app.add_subcommand("rank", "Rank reward candidates with MCTS on seeded tracks");
  sub->add_option("files", a->files, "Reward spec files (.rwd); '-' reads stdin")->required();
  sub->add_option("--tracks", a->config.tracks, "Number of evaluation tracks N");
  sub->add_option("--seed", a->config.seed0, "First evaluation track seed s0");
  sub->add_option("--iterations", a->config.mcts.iterations, "MCTS iterations per decision K");
  sub->add_option("--budget-steps", a->budget_steps, "Per-decision budget in simulator steps instead");
  sub->add_option("--depth", a->config.mcts.depth, "Rollout depth H");
  sub->add_option("--c", a->config.mcts.c, "Exploration constant c");
  sub->add_option("--gamma", a->config.mcts.gamma, "Discount factor");
  sub->add_option("--rollout-seed", a->config.mcts.seed, "Seed of the rollout RNG");
  sub->add_flag("--normalize", a->config.mcts.normalize, "Rescale returns by the tree's min/max");
  sub->add_flag("--adaptive", a->config.adaptive, "Stop spending episodes on settled candidates");
  sub->add_option("--threads", a->config.threads, "Worker threads (0 = all cores)");
  sub->add_flag("--no-references", a->no_references, "Skip the hold / pure-pursuit rows");
  a->env.Add(*sub);
  sub->add_option("--trace-seed", a->trace_seed, "Seed whose trajectories --trace writes");
  sub->add_option("--trace", a->trace_path, "CSV of every candidate's trajectory on the trace seed");
  sub->add_option("--tree-at", a->tree_at, "STEP FILE.json: search trees at that decision")->expected(2);
  sub->add_flag("--json", a->json, "Machine-readable output");
  sub->callback([a, &ctx] { ctx.exit_code = RunRank(*a); });
});

}  // namespace
}  // namespace ra::cli
