// `rewardaudit experiment ranking-agreement`: the product's central claim measured (docs/dqn.md,
// issue 5 item 6, issue 17). The studies live in experiments/ranking_agreement/ (the
// fixed-speed study in speed_study.h, the ladder study in ladder_study.h); this file parses
// the arguments, loads the spec files, shows progress and writes results.json and
// results.md into --out-dir (the ladder study also its SVG plots); `experiment plot` draws
// those plots again from a results.json already written. `experiment distance-regret`
// validates the analysis module's distance against the planner's regret
// (experiments/distance_regret/, docs/analysis.md).
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <variant>
#include <vector>

#include "cli/cli_io.h"
#include "cli/command_echo.h"
#include "cli/experiment_predictive.h"
#include "cli/command_registry.h"
#include "cli/progress_bar.h"
#include "cli/spec_files.h"
#include "experiments/distance_regret/distance_regret.h"
#include "experiments/ranking_agreement/ladder_plots.h"
#include "experiments/ranking_agreement/ladder_study.h"
#include "experiments/ranking_agreement/speed_study.h"
#include "mcts/ladder_config.h"
#include "plots/svg_files.h"

namespace ra::cli {
namespace {

struct ExperimentArgs {
  // The fixed-speed study's options; the ladder study takes its shared ones from here too.
  experiments::SpeedStudyArgs speed;
  std::string out_dir = "experiments/ranking_agreement";
  bool variants_given = false;  // --dqn-variants on the command line
  // The ladder study (experiments/ranking_agreement/ladder_study.h) runs when --ladder is given.
  std::string ladder;
  std::string budget_ladder = "iterations=5,10,20,50,200";
  std::vector<std::int64_t> dqn_checkpoints = {25000, 50000, 100000, 200000};
  double budget_speed = 10.0;
  std::vector<std::string> spec_files;
  int bootstrap = 1000;
  std::vector<std::string> rollouts = {"random"};
};

// A progress bar on stderr per phase (nothing when stderr is not a terminal).
experiments::ProgressFor Bars() {
  return [](const std::string& label) -> std::function<void(double)> {
    auto bar = std::make_shared<ProgressBar>(label);
    auto callback = bar->Callback();
    if (!callback) return {};
    return [bar, callback](double f) { callback(f); };
  };
}

Result<std::vector<experiments::StudyReward>> Load(const std::vector<std::string>& paths) {
  RA_ASSIGN_OR_RETURN(auto specs, LoadSpecs(paths));
  std::vector<experiments::StudyReward> out;
  for (LoadedSpec& s : specs) out.push_back({s.path, s.name, std::move(s.reward)});
  return out;
}

int Fail(const Error& e, int code) {
  std::fprintf(stderr, "error: %s\n", e.message.c_str());
  return code;
}

// The ladder study's arguments from the command line; an exit code on a usage error.
std::variant<experiments::LadderStudyArgs, int> LadderArgs(const ExperimentArgs& a) {
  experiments::LadderStudyArgs s;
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
    for (int r = 1; r <= 5; ++r) s.specs.push_back(a.speed.specs_dir + "/paper_r" + std::to_string(r) + ".rwd");
  }
  s.dqn_checkpoints = a.dqn_checkpoints;
  s.budget_speed = a.budget_speed;
  s.tracks = a.speed.tracks;
  s.seed0 = a.speed.seed0;
  s.dqn_steps = a.speed.dqn_steps;
  s.train_seeds = a.speed.train_seeds;
  // The ladder study trains one variant. Unless asked otherwise it is the one that learns
  // the task (issue 17): the first run of the study used the two-variant default's first,
  // the paper observation, whose agents leave the lane within ~60 steps.
  if (a.variants_given && a.speed.variants.size() != 1) {
    std::fprintf(stderr, "error: --dqn-variants: the ladder study trains one variant (spec or steering)\n");
    return kExitUsage;
  }
  s.variant = a.variants_given ? a.speed.variants.front() : "steering";
  s.frame_stack = a.speed.frame_stack;
  s.iterations = a.speed.iterations;
  s.max_steps = a.speed.max_steps;
  s.threads = a.speed.threads;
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
  s.command_line = a.speed.command_line;
  return s;
}

// The ladder study's SVGs into `dir`, each file named on stderr.
int WritePlots(const std::string& dir, const nlohmann::json& results) {
  auto files = experiments::LadderStudyPlots(results);
  if (!files) return Fail(files.error(), kExitUsage);
  for (const experiments::PlotFile& f : *files) {
    const std::string path = dir + "/" + f.name;
    if (auto w = plots::WriteSvgFile(path, f.svg); !w) return Fail(w.error(), kExitFailure);
    std::fprintf(stderr, "wrote %s\n", path.c_str());
  }
  return kExitOk;
}

// `experiment plot RESULTS.json`: the plots of a finished ladder study, next to its file.
// A results.json from before the DQN means were recorded gets them from results.md.
int PlotResults(const std::string& path) {
  auto text = ReadInput(path);
  if (!text) return Fail(text.error(), kExitUsage);
  nlohmann::json results = nlohmann::json::parse(*text, nullptr, false);
  if (results.is_discarded()) {
    std::fprintf(stderr, "error: %s is not JSON\n", path.c_str());
    return kExitUsage;
  }
  const std::filesystem::path dir = std::filesystem::path(path).parent_path();
  if (auto md = ReadInput((dir / "results.md").string()); md) experiments::AddDqnFromMarkdown(results, *md);
  return WritePlots(dir.empty() ? "." : dir.string(), results);
}

int RunLadder(const ExperimentArgs& a) {
  auto parsed = LadderArgs(a);
  if (const int* code = std::get_if<int>(&parsed)) return *code;
  const auto& args = std::get<experiments::LadderStudyArgs>(parsed);
  if (auto v = experiments::ValidateLadderStudy(args); !v) return Fail(v.error(), kExitUsage);
  auto rewards = Load(args.specs);
  if (!rewards) return kExitFailure;
  auto study = experiments::RunLadderStudy(args, *rewards, Bars());
  if (!study) return Fail(study.error(), kExitFailure);
  const nlohmann::json results = experiments::LadderStudyJson(*study);
  if (int code = WriteExperimentResults(a.out_dir, results, experiments::LadderStudyMarkdown(*study)); code != kExitOk) {
    return code;
  }
  return WritePlots(a.out_dir, results);
}

int RunExperiment(const ExperimentArgs& a) {
  if (auto v = experiments::ValidateSpeedStudy(a.speed); !v) return Fail(v.error(), kExitUsage);
  std::vector<std::string> paths;
  for (int r = 1; r <= 5; ++r) paths.push_back(a.speed.specs_dir + "/paper_r" + std::to_string(r) + ".rwd");
  auto rewards = Load(paths);
  if (!rewards) return kExitFailure;
  auto study = experiments::RunSpeedStudy(a.speed, *rewards, Bars());
  if (!study) {
    return Fail(study.error(), study.error().kind == ErrorKind::kInvalidArgument ? kExitUsage : kExitFailure);
  }
  return WriteExperimentResults(a.out_dir, experiments::SpeedStudyJson(*study),
                                experiments::SpeedStudyMarkdown(*study));
}

struct DistanceRegretCliArgs {
  experiments::DistanceRegretArgs study;
  std::string specs_dir = "experiments/reward_suite/specs";
  std::string out_dir = "experiments/distance_regret";
};

// Every *.rwd of the directory, by name.
int RunDistanceRegret(const DistanceRegretCliArgs& a) {
  std::vector<std::string> paths;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(a.specs_dir, ec)) {
    if (e.path().extension() == ".rwd") paths.push_back(e.path().string());
  }
  if (ec || paths.empty()) {
    std::fprintf(stderr, "error: --specs-dir %s: no .rwd files\n", a.specs_dir.c_str());
    return kExitUsage;
  }
  std::sort(paths.begin(), paths.end());
  std::vector<experiments::DistanceRegretInput> inputs;
  for (const std::string& p : paths) {
    auto text = ReadInput(p);
    if (!text) return Fail(text.error(), kExitUsage);
    inputs.push_back({SpecName(p), *text});
  }
  auto study = experiments::RunDistanceRegret(a.study, inputs);
  if (!study) {
    return Fail(study.error(), study.error().kind == ErrorKind::kInvalidArgument ? kExitUsage : kExitFailure);
  }
  return WriteExperimentResults(a.out_dir, experiments::DistanceRegretJson(*study),
                                experiments::DistanceRegretMarkdown(*study));
}

CommandRegistrar experiment_command("experiment", [](CLI::App& app, CliContext& ctx) {
  CLI::App* sub = app.add_subcommand("experiment", "Reproducible experiments");
  sub->require_subcommand(1);
  auto a = std::make_shared<ExperimentArgs>();
  CLI::App* ra = sub->add_subcommand("ranking-agreement",
                                     "Train DQN on the paper rewards and compare with the MCTS ranking");
  ra->add_option("--specs-dir", a->speed.specs_dir, "Directory with paper_r1.rwd … paper_r5.rwd");
  ra->add_option("--out-dir", a->out_dir, "Where results.md and results.json go");
  ra->add_option("--tracks", a->speed.tracks, "Evaluation tracks N (seeds s0..s0+N-1)");
  ra->add_option("--seed", a->speed.seed0, "First evaluation track seed s0");
  ra->add_option("--dqn-steps", a->speed.dqn_steps, "Training steps per agent");
  ra->add_option("--train-seeds", a->speed.train_seeds, "Training seeds per reward");
  ra->add_option("--dqn-variants", a->speed.variants, "DQN variants: spec, steering (comma-separated)")
      ->delimiter(',');
  ra->add_option("--frame-stack", a->speed.frame_stack,
                 "Observations per DQN input (1 = memoryless; 4 with variant spec = the paper-faithful agent)");
  ra->add_option("--speeds", a->speed.speeds, "Evaluation speeds, m/s (comma-separated)")->delimiter(',');
  ra->add_option("--iterations", a->speed.iterations, "MCTS iterations per decision");
  ra->add_option("--max-steps", a->speed.max_steps, "Episode step limit (training and evaluation)");
  ra->add_option("--threads", a->speed.threads, "Threads (0 = all cores)");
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
    a->speed.command_line = CommandLineOf(*ra, "rewardaudit experiment ranking-agreement");
    a->variants_given = ra->get_option("--dqn-variants")->count() > 0;
    ctx.exit_code = a->ladder.empty() ? RunExperiment(*a) : RunLadder(*a);
  });
  auto dr = std::make_shared<DistanceRegretCliArgs>();
  CLI::App* drc = sub->add_subcommand(
      "distance-regret", "Correlate the reward distance (with and without canonicalisation) with MCTS regret");
  drc->add_option("--specs-dir", dr->specs_dir, "Directory of the reward suite (every *.rwd)");
  drc->add_option("--out-dir", dr->out_dir, "Where results.md and results.json go");
  drc->add_option("--tracks", dr->study.tracks, "Shared planner tracks");
  drc->add_option("--seed", dr->study.seed0, "First track seed");
  drc->add_option("--iterations", dr->study.iterations, "MCTS iterations per decision");
  drc->add_option("--depth", dr->study.depth, "MCTS horizon, steps");
  drc->add_option("--max-steps", dr->study.max_steps, "Episode step limit");
  drc->add_option("--coverage-tracks", dr->study.coverage_tracks, "Distance: coverage tracks");
  drc->add_option("--transitions", dr->study.transitions, "Distance: sampled transitions");
  drc->add_option("--bootstrap", dr->study.bootstrap, "Reward resamples for the correlation intervals");
  drc->add_option("--threads", dr->study.threads, "Threads (0 = all cores)");
  drc->callback([dr, &ctx, drc] {
    dr->study.command_line = "rewardaudit experiment distance-regret";
    for (const CLI::Option* o : drc->get_options()) {
      if (o->count() == 0 || o->get_name() == "--help") continue;
      dr->study.command_line += " " + o->get_name() + " " + o->results().front();
    }
    ctx.exit_code = RunDistanceRegret(*dr);
  });
  AddPredictiveValidity(*sub, ctx);
  auto results = std::make_shared<std::string>();
  CLI::App* plot = sub->add_subcommand(
      "plot", "Draw the ladder study's SVGs next to an existing results.json (no rerun)");
  plot->add_option("results", *results, "results.json of `ranking-agreement --ladder`")->required();
  plot->callback([results, &ctx] { ctx.exit_code = PlotResults(*results); });
});

}  // namespace
}  // namespace ra::cli
