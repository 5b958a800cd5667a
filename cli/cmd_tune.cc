// `rewardaudit tune FILE`: tune a spec's ranged parameters for the MCTS ranking metric
// on a fixed small seed set (NLopt BOBYQA or DIRECT-L, docs/references.md).
#include <cstdio>
#include <memory>
#include <optional>
#include <string>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "baselines/tune.h"
#include "cli/cli_io.h"
#include "cli/command_registry.h"
#include "cli/env_options.h"

namespace ra::cli {
namespace {

struct TuneArgs {
  std::string file;
  int budget = 20;
  int tracks = 5;
  std::optional<std::uint64_t> seed;
  std::optional<int> iterations;
  std::string algorithm = "bobyqa";
  EnvOptions env;
  bool json = false;
};

std::string Params(const baselines::TuneResult& r, const baselines::TunePoint& p) {
  std::string s;
  for (std::size_t i = 0; i < r.names.size(); ++i) {
    s += fmt::format("{}{}={:.6g}", i ? " " : "", r.names[i], p.x[i]);
  }
  return s;
}

int RunTune(const TuneArgs& a) {
  auto env = a.env.Resolve();
  if (!env) {
    std::fprintf(stderr, "error: %s\n", Describe(env.error()).c_str());
    return kExitUsage;
  }
  auto text = ReadInput(a.file);
  if (!text) {
    std::fprintf(stderr, "error: %s\n", Describe(text.error()).c_str());
    return kExitUsage;
  }
  baselines::TuneConfig config;
  config.budget = a.budget;
  config.algorithm = *solvers::BoxAlgorithmFromName(a.algorithm);
  config.rank.env = *env;
  config.rank.tracks = a.tracks;
  if (a.seed) config.rank.seed0 = *a.seed;
  if (a.iterations) config.rank.mcts.iterations = *a.iterations;
  RunControl control;
  if (!a.json && StderrIsTerminal()) {
    control.on_progress = [](double f) { DrawProgress("tune", f, -1); };
  }
  auto r = baselines::Tune(*text, config, control);
  if (control.on_progress) EndProgress();
  if (!r) {
    std::fprintf(stderr, "error: %s: %s\n", a.file.c_str(), Describe(r.error()).c_str());
    return r.error().kind == ErrorKind::kCancelled ? kExitFailure : kExitUsage;
  }
  if (a.json) {
    nlohmann::json j = baselines::ToJson(*r);
    j["config"] = {{"budget", config.budget},
                   {"algorithm", a.algorithm},
                   {"rank", mcts::ToJson(config.rank)}};
    std::printf("%s\n", j.dump(2).c_str());
    return kExitOk;
  }
  std::printf("%s", fmt::format("{:>4}  {:>10}  {:>12}  params\n", "eval", "mean steps", "mean return").c_str());
  for (std::size_t i = 0; i < r->trace.size(); ++i) {
    const auto& p = r->trace[i];
    std::printf("%s", fmt::format("{:>4}  {:>10.2f}  {:>12.4f}  {}\n", i + 1, p.mean_steps,
                                  p.mean_return, Params(*r, p)).c_str());
  }
  std::printf("%s", fmt::format("\nstatus  {} ({})\nstart   {}  (mean steps {:.2f}, return {:.4f})\n"
                                "best    {}  (mean steps {:.2f}, return {:.4f})\n\n",
                                solvers::SolveStatusName(r->status), r->reason, Params(*r, r->start),
                                r->start.mean_steps, r->start.mean_return, Params(*r, r->best),
                                r->best.mean_steps, r->best.mean_return).c_str());
  std::printf("# tuned spec\n%s", r->rewritten_source.c_str());
  if (!r->rewritten_source.ends_with('\n')) std::printf("\n");
  return kExitOk;
}

CommandRegistrar tune_command("tune", [](CLI::App& app, CliContext& ctx) {
  auto args = std::make_shared<TuneArgs>();
  CLI::App* sub = app.add_subcommand("tune", "Tune a spec's ranged params for the MCTS metric (NLopt)");
  sub->add_option("file", args->file, "Reward spec file ('-' for stdin)")->required();
  sub->add_option("--budget", args->budget, "Objective evaluations (each one MCTS ranking)")
      ->check(CLI::Range(1, baselines::kMaxTuneBudget));
  sub->add_option("--tracks", args->tracks, "Tracks in the fixed tuning seed set")
      ->check(CLI::Range(1, mcts::kMaxTracks));
  sub->add_option("--seed", args->seed, "First seed of the tuning set (default 1000000)");
  sub->add_option("--iterations", args->iterations, "MCTS iterations per decision");
  sub->add_option("--algorithm", args->algorithm, "bobyqa | direct")
      ->check(CLI::IsMember({"bobyqa", "direct"}));
  args->env.Add(*sub);
  sub->add_flag("--json", args->json, "Machine-readable output");
  sub->callback([args, &ctx] { ctx.exit_code = RunTune(*args); });
});

}  // namespace
}  // namespace ra::cli
