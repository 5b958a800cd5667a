// `rewardaudit compare A.rwd B.rwd ...`: reward analysis before any search (issue 26,
// docs/analysis.md): an equivalence certificate for every pair (equivalent with the reason,
// not_equivalent with a replayed counterexample, or unknown), the equivalence classes, the
// DARD/STARC distance matrix with bootstrap intervals, and each reward's Kendall tau on the
// trajectory bank with its most common inversion. A spec may end in a
// `shaping GAMMA : POTENTIAL` line (analysis/candidate.h). Exit 0 when every file compiles,
// 1 when one does not, 2 on usage errors.
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "analysis/compare.h"
#include "cli/cli_io.h"
#include "cli/command_registry.h"
#include "cli/env_options.h"
#include "cli/spec_files.h"
#include "plots/distance_heatmap.h"

namespace ra::cli {
namespace {

struct CompareArgs {
  std::vector<std::string> files;
  bool json = false;
  std::string svg;  // the distance matrix as a heatmap
  int tracks = 10;
  std::uint64_t seed = 0;
  int transitions = 10000;
  int bootstrap = 200;
  double gamma = 0.99;
  bool mpc = false;
  EnvOptions env;
};

int RunCompare(const CompareArgs& args) {
  auto env = args.env.Resolve();
  if (!env) {
    std::fprintf(stderr, "error: %s\n", Describe(env.error()).c_str());
    return kExitUsage;
  }
  if (args.tracks < 1 || args.transitions < 1 || args.bootstrap < 0 || !(args.gamma > 0 && args.gamma <= 1)) {
    std::fprintf(stderr, "error: --tracks and --transitions must be >= 1, --bootstrap >= 0, --gamma in (0, 1]\n");
    return kExitUsage;
  }
  std::vector<analysis::Candidate> candidates;
  bool failed = false;
  for (const std::string& path : args.files) {
    auto text = ReadInput(path);
    if (!text) {
      std::fprintf(stderr, "%s: error: %s\n", path.c_str(), text.error().message.c_str());
      return kExitUsage;
    }
    auto c = analysis::ParseCandidate(SpecName(path), *text);
    if (!c) {
      std::fprintf(stderr, "%s\n", FormatSpecError(path, c.error()).c_str());
      failed = true;
      continue;
    }
    candidates.push_back(std::move(*c));
  }
  if (failed) return kExitFailure;
  analysis::CompareOptions options;
  options.env = *env;
  options.gamma = args.gamma;
  options.tracks = args.tracks;
  options.track_seed = args.seed;
  options.transitions = args.transitions;
  options.bootstrap = args.bootstrap;
  options.mpc = args.mpc;
  const analysis::CompareReport report = analysis::CompareCandidates(candidates, options);
  const nlohmann::json j = analysis::ToJson(report);
  if (!args.svg.empty()) {
    auto svg = plots::DistanceHeatmapSvg(j);
    if (!svg) {
      std::fprintf(stderr, "error: %s\n", svg.error().message.c_str());
      return kExitFailure;
    }
    if (auto w = WriteFile(args.svg, *svg); !w) {
      std::fprintf(stderr, "error: %s\n", w.error().message.c_str());
      return kExitUsage;
    }
  }
  if (args.json) {
    std::printf("%s\n", j.dump(2).c_str());
  } else {
    std::fputs(analysis::ToText(report).c_str(), stdout);
  }
  return kExitOk;
}

CommandRegistrar compare_command("compare", [](CLI::App& app, CliContext& ctx) {
  auto args = std::make_shared<CompareArgs>();
  auto* sub = app.add_subcommand(
      "compare", "Compare rewards without search: equivalence certificates, distance matrix, trajectory-bank tau");
  sub->add_option("files", args->files, "Reward spec files (.rwd)")->required()->expected(1, -1);
  sub->add_flag("--json", args->json, "Print a JSON report");
  sub->add_option("--svg", args->svg, "Write the distance matrix as an SVG heatmap to this file");
  sub->add_option("--tracks", args->tracks, "Shared tracks for the bank and the distance's coverage")
      ->capture_default_str();
  sub->add_option("--seed", args->seed, "First track seed")->capture_default_str();
  sub->add_option("--transitions", args->transitions, "Distance: sampled transitions")->capture_default_str();
  sub->add_option("--bootstrap", args->bootstrap, "Distance: bootstrap resamples (0: no interval)")
      ->capture_default_str();
  sub->add_option("--gamma", args->gamma, "Discount of returns (the planner's)")->capture_default_str();
  sub->add_flag("--mpc", args->mpc,
                "Add the MPC optimum (one Ipopt tracking solve per track, ~0.5 CPU-s each) to the trajectory bank");
  args->env.Add(*sub);
  sub->callback([args, &ctx] { ctx.exit_code = RunCompare(*args); });
});

}  // namespace
}  // namespace ra::cli
