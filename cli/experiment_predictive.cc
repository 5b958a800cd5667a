// Parses the study's flags, resolves the rewards (spec files, or one half of the suite's
// committed split), runs or re-scores the study and writes results.json, results.md and
// the scatter plots into --out-dir.
#include "cli/experiment_predictive.h"

#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli/cli_io.h"
#include "cli/command_echo.h"
#include "cli/progress_bar.h"
#include "cli/spec_files.h"
#include "experiments/predictive_validity/predictive_study.h"
#include "plots/svg_files.h"

namespace ra::cli {
namespace {
// A named namespace inside the anonymous one: in a unity build this file shares a
// translation unit with other command files whose helpers have the same names (docs/build.md).
namespace pv {

struct PredictiveCliArgs {
  experiments::PredictiveArgs study;
  std::string suite = "experiments/reward_suite";  // holds split.json and specs/
  std::string half;                               // "design" or "validation": that half of split.json
  std::string rollout = "random";
  std::string out_dir;
  std::string rescore;                            // a results.json to score again
  bool no_paper_agent = false;
};

int Fail(const Error& e, int code) {
  std::fprintf(stderr, "error: %s%s%s\n", e.field.empty() ? "" : e.field.c_str(), e.field.empty() ? "" : ": ",
               e.message.c_str());
  return code;
}

// The half's spec files, in split.json's order.
Result<std::vector<std::string>> HalfSpecs(const std::string& suite, const std::string& half) {
  RA_ASSIGN_OR_RETURN(std::string text, ReadInput(suite + "/split.json"));
  const nlohmann::json split = nlohmann::json::parse(text, nullptr, false);
  if (split.is_discarded() || !split.contains(half) || !split.at(half).is_array()) {
    return FieldError("half", suite + "/split.json has no list \"" + half + "\"");
  }
  std::vector<std::string> out;
  for (const auto& name : split.at(half)) out.push_back(suite + "/specs/" + name.get<std::string>() + ".rwd");
  return out;
}

int WriteAll(const std::string& dir, const experiments::PredictiveRaw& raw) {
  const experiments::PredictiveScores scores = experiments::ScorePredictive(raw);
  const int code = WriteExperimentResults(dir, experiments::PredictiveJson(raw, scores),
                                          experiments::PredictiveMarkdown(raw, scores));
  if (code != kExitOk) return code;
  auto plots = experiments::PredictivePlots(scores, raw.names);
  if (!plots) return Fail(plots.error(), kExitFailure);
  for (const experiments::PredictivePlot& p : *plots) {
    if (auto w = plots::WriteSvgFile(dir + "/" + p.name, p.svg); !w) return Fail(w.error(), kExitFailure);
  }
  return kExitOk;
}

int Rescore(const PredictiveCliArgs& a) {
  auto text = ReadInput(a.rescore);
  if (!text) return Fail(text.error(), kExitUsage);
  const nlohmann::json j = nlohmann::json::parse(*text, nullptr, false);
  auto raw = experiments::PredictiveRawFromJson(j);
  if (!raw) return Fail(raw.error(), kExitUsage);
  const std::string dir = a.out_dir.empty() ? std::filesystem::path(a.rescore).parent_path().string() : a.out_dir;
  return WriteAll(dir.empty() ? "." : dir, *raw);
}

int Run(PredictiveCliArgs a) {
  if (!a.rescore.empty()) return Rescore(a);
  if (!a.half.empty()) {
    auto specs = HalfSpecs(a.suite, a.half);
    if (!specs) return Fail(specs.error(), kExitUsage);
    a.study.specs.insert(a.study.specs.end(), specs->begin(), specs->end());
  }
  auto rollout = mcts::RolloutFromName(a.rollout);
  if (!rollout) return Fail(rollout.error(), kExitUsage);
  a.study.rollout = *rollout;
  a.study.paper_agent = !a.no_paper_agent;
  if (auto v = experiments::ValidatePredictive(a.study); !v) return Fail(v.error(), kExitUsage);
  auto specs = LoadSpecs(a.study.specs);
  if (!specs) return kExitFailure;
  std::vector<experiments::StudyReward> rewards;
  for (LoadedSpec& s : *specs) rewards.push_back({s.path, s.name, std::move(s.reward)});
  const experiments::ProgressFor bars = [](const std::string& label) -> std::function<void(double)> {
    auto bar = std::make_shared<ProgressBar>(label);
    auto callback = bar->Callback();
    if (!callback) return {};
    return [bar, callback](double f) { callback(f); };
  };
  std::optional<experiments::PredictiveRaw> agents;
  if (!a.study.agents_from.empty()) {
    auto text = ReadInput(a.study.agents_from);
    if (!text) return Fail(text.error(), kExitUsage);
    auto from = experiments::PredictiveRawFromJson(nlohmann::json::parse(*text, nullptr, false));
    if (!from) return Fail(from.error(), kExitUsage);
    agents = std::move(*from);
  }
  auto raw = experiments::RunPredictiveStudy(a.study, rewards, bars, agents ? &*agents : nullptr);
  if (!raw) return Fail(raw.error(), raw.error().kind == ErrorKind::kInvalidArgument ? kExitUsage : kExitFailure);
  return WriteAll(a.out_dir.empty() ? "." : a.out_dir, *raw);
}

}  // namespace pv
}  // namespace

void AddPredictiveValidity(CLI::App& experiment, CliContext& ctx) {
  auto a = std::make_shared<pv::PredictiveCliArgs>();
  CLI::App* sub = experiment.add_subcommand(
      "predictive-validity",
      "How well planner, learnability, the combined rule and a training probe predict trained agents");
  sub->add_option("--specs", a->study.specs, "Reward spec files");
  sub->add_option("--half", a->half, "design or validation: that half of the suite's split.json");
  sub->add_option("--suite", a->suite, "The reward suite's directory (split.json, specs/)");
  sub->add_option("--out-dir", a->out_dir, "Where results.json, results.md and the plots go");
  sub->add_option("--speeds", a->study.speeds, "Levels, m/s (comma-separated)")->delimiter(',');
  sub->add_option("--tracks", a->study.tracks, "Evaluation tracks shared by every side");
  sub->add_option("--seed", a->study.seed0, "First track seed");
  sub->add_option("--dqn-steps", a->study.dqn_steps, "Training steps per agent");
  sub->add_option("--train-seeds", a->study.train_seeds, "Training seeds per reward and level");
  sub->add_option("--probe-fraction", a->study.probe_fraction, "The probe: the training evaluated at this share");
  sub->add_flag("--no-paper-agent", a->no_paper_agent, "Skip the paper-faithful agent");
  sub->add_option("--paper-speed", a->study.paper_speed, "Speed of the paper-faithful agent, m/s");
  sub->add_option("--paper-frame-stack", a->study.paper_frame_stack, "Frames of the paper-faithful agent");
  sub->add_option("--iterations", a->study.iterations, "Planner K (fixed per decision)");
  sub->add_option("--depth", a->study.depth, "Planner horizon H, steps");
  sub->add_option("--gamma", a->study.gamma, "Planner discount");
  sub->add_option("--rollout", a->rollout, "Planner rollout policy");
  sub->add_option("--learnability-tracks", a->study.learnability.tracks, "Learnability: tracks measured");
  sub->add_option("--learnability-rollouts", a->study.learnability.rollouts, "Learnability: rollouts per leaf");
  sub->add_option("--learnability-max-k", a->study.learnability.max_k, "Learnability: deepest lookahead");
  sub->add_option("--max-steps", a->study.max_steps, "Episode step limit");
  sub->add_option("--threads", a->study.threads, "Threads (0 = all cores; the numbers do not depend on it)");
  sub->add_option("--bootstrap", a->study.bootstrap, "Reward resamples per interval");
  sub->add_option("--rescore", a->rescore, "Score an existing results.json again (no measurement)");
  sub->add_option("--agents-from", a->study.agents_from,
                  "Take the trained agents from this results.json (same rewards and training config); "
                  "measure only planner and learnability");
  sub->callback([a, &ctx, sub] {
    a->study.command_line = CommandLineOf(*sub, "rewardaudit experiment predictive-validity");
    ctx.exit_code = pv::Run(*a);
  });
}

}  // namespace ra::cli
