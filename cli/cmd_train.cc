// `rewardaudit train FILE`: train a DQN agent with a reward spec (docs/dqn.md), evaluate its
// greedy policy on the audit's evaluation tracks, optionally save the model and curve.
// `--eval-at S1,S2,...` also evaluates the greedy policy on the same tracks after those
// training steps: the learning curve on the audit's tracks, not on the training episodes.
#include <cstdio>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "cli/cli_io.h"
#include "cli/command_registry.h"
#include "cli/env_options.h"
#include "cli/progress_bar.h"
#include "cli/spec_files.h"
#include "dqn/checkpoint.h"
#include "dqn/dqn_config.h"
#include "dqn/dqn_policy.h"
#include "dqn/trainer.h"

namespace ra::cli {
namespace {

struct TrainArgs {
  std::string file;
  std::string config_file;  // DqnConfig JSON
  std::optional<std::int64_t> steps;
  std::optional<std::uint64_t> seed;
  bool double_dqn = false;
  std::optional<int> frame_stack;
  std::vector<std::int64_t> eval_at;
  EnvOptions env;
  int eval_tracks = 100;
  std::uint64_t eval_seed = 0;
  std::optional<double> eval_speed;
  int threads = 0;
  std::string out;
  std::string curve;
  bool json = false;
};

Result<dqn::DqnConfig> ResolveConfig(const TrainArgs& a) {
  dqn::DqnConfig config;
  if (!a.config_file.empty()) {
    RA_ASSIGN_OR_RETURN(auto text, ReadInput(a.config_file));
    const auto j = nlohmann::json::parse(text, nullptr, /*allow_exceptions=*/false);
    if (j.is_discarded()) return MakeError(ErrorKind::kParse, "bad_json", a.config_file + ": not valid JSON");
    auto parsed = dqn::DqnConfigFromJson(j);
    if (!parsed) return parsed;
    config = *parsed;
  }
  // --env/--speed/--max-steps override the config file's env only when given.
  if (!a.env.env_file.empty()) {
    RA_ASSIGN_OR_RETURN(auto env, a.env.Resolve());
    config.env = env;
  }
  if (a.env.speed) config.env.speed = *a.env.speed;
  if (a.env.max_steps) config.env.max_steps = *a.env.max_steps;
  if (a.steps) config.steps = *a.steps;
  if (a.seed) config.seed = *a.seed;
  if (a.double_dqn) config.double_dqn = true;
  if (a.frame_stack) config.frame_stack = *a.frame_stack;
  RA_TRY(config.Validate());
  return config;
}

nlohmann::json TrainingJson(const dqn::TrainResult& t) {
  // The last 10 % of training episodes: how the agent was doing when training stopped.
  const auto& eps = t.curve.episodes;
  const std::size_t tail = std::max<std::size_t>(1, eps.size() / 10);
  double steps = 0, ret = 0;
  for (std::size_t i = eps.size() > tail ? eps.size() - tail : 0; i < eps.size(); ++i) {
    steps += eps[i].steps;
    ret += eps[i].total_reward;
  }
  const double n = eps.empty() ? 1.0 : static_cast<double>(std::min(tail, eps.size()));
  return {{"env_steps", t.env_steps},
          {"updates", t.updates},
          {"episodes", t.episodes},
          {"wall_s", t.wall_s},
          {"eval_wall_s", t.eval_wall_s},
          {"steps_per_s", t.steps_per_s},
          {"last_episodes_mean_steps", steps / n},
          {"last_episodes_mean_return", ret / n}};
}

int RunTrain(const TrainArgs& a) {
  auto config = ResolveConfig(a);
  if (!config) {
    std::fprintf(stderr, "error: %s\n", config.error().message.c_str());
    return kExitUsage;
  }
  sim::EvaluationPlan plan;
  plan.env = config->env;
  if (a.eval_speed) plan.env.speed = *a.eval_speed;
  plan.seed0 = a.eval_seed;
  plan.tracks = a.eval_tracks;
  plan.threads = a.threads;
  if (a.eval_tracks < 1 || a.eval_tracks > 10000) {
    std::fprintf(stderr, "error: --eval-tracks must be in [1, 10000]\n");
    return kExitUsage;
  }
  if (auto v = plan.env.Validate(); !v) {
    std::fprintf(stderr, "error: %s\n", v.error().message.c_str());
    return kExitUsage;
  }
  auto spec = LoadSpec(a.file);  // prints FILE:LINE:COL: error: ... itself
  if (!spec) return kExitFailure;

  dqn::CurveEvaluation evaluations{.at_steps = a.eval_at, .plan = plan, .name = spec->name};
  dqn::TrainResult trained;
  {
    ProgressBar bar("training");
    RunControl control;
    control.on_progress = bar.Callback();
    auto r = dqn::Train(spec->reward, *config, control, evaluations);
    if (!r) {
      std::fprintf(stderr, "error: %s\n", r.error().message.c_str());
      return r.error().field == "eval_at" ? kExitUsage : kExitFailure;
    }
    trained = std::move(*r);
  }
  auto net = std::make_shared<const dqn::Mlp>(trained.network);
  sim::PolicyStats stats;
  const auto& evals = trained.curve.evaluations;
  if (!evals.empty() && evals.back().step == trained.env_steps) {
    stats = evals.back().stats;  // the last curve point is the final network on the same plan
  } else {
    ProgressBar bar("evaluating");
    RunControl control;
    control.on_progress = bar.Callback();
    auto r = dqn::Evaluate(net, spec->name, spec->reward, plan, control);
    if (!r) {
      std::fprintf(stderr, "error: %s\n", r.error().message.c_str());
      return kExitUsage;
    }
    stats = std::move(*r);
  }
  const nlohmann::json training = TrainingJson(trained);
  if (!a.out.empty()) {
    dqn::Checkpoint cp{.config = *config,
                       .network = trained.network,
                       .reward_name = spec->name,
                       .reward_source = spec->reward->Source(),
                       .training = training};
    if (auto s = dqn::SaveCheckpoint(a.out, cp); !s) {
      std::fprintf(stderr, "error: %s\n", s.error().message.c_str());
      return kExitFailure;
    }
  }
  if (!a.curve.empty()) {
    const bool as_json = a.curve.size() >= 5 && a.curve.ends_with(".json");
    const std::string text = as_json ? dqn::ToJson(trained.curve).dump() : dqn::ToCsv(trained.curve);
    if (auto s = WriteFile(a.curve, text); !s) {
      std::fprintf(stderr, "error: %s\n", s.error().message.c_str());
      return kExitFailure;
    }
  }
  if (a.json) {
    nlohmann::json j = {{"reward", spec->name},
                        {"config", dqn::ToJson(*config)},
                        {"training", training},
                        {"evaluation", sim::ToJson(stats)},
                        {"evaluation_plan", {{"seed0", plan.seed0},
                                             {"tracks", plan.tracks},
                                             {"env", sim::ToJson(plan.env)}}}};
    if (!a.out.empty()) j["model"] = a.out;
    if (!evals.empty()) j["evaluations"] = dqn::ToJson(trained.curve)["evaluations"];
    std::printf("%s\n", j.dump(2).c_str());
  } else {
    std::printf("%s", fmt::format("trained {} for {} steps ({} episodes, {} updates) in {:.1f} s: {:.0f} steps/s\n",
                                  spec->name, trained.env_steps, trained.episodes, trained.updates,
                                  trained.wall_s, trained.steps_per_s).c_str());
    std::printf("%s", fmt::format("greedy policy on {} tracks from seed {} at {} m/s:\n"
                                  "  mean steps   {:.1f}  95% CI [{:.1f}, {:.1f}]  median {:.0f}\n"
                                  "  success      {:.0f}%\n"
                                  "  mean |d|     {:.4f} m   mean |psi| {:.4f} rad\n"
                                  "  mean return  {:.3f}\n",
                                  plan.tracks, plan.seed0, plan.env.speed, stats.mean_steps,
                                  stats.ci95.lo, stats.ci95.hi, stats.median_steps,
                                  100 * stats.success_rate, stats.mean_abs_d, stats.mean_abs_psi,
                                  stats.mean_return).c_str());
    if (!evals.empty()) {
      std::printf("learning curve (greedy, same tracks):\n%10s %10s %8s %10s\n", "step", "mean steps",
                  "success", "mean |d|");
      for (const dqn::EvaluationRow& e : evals) {
        std::printf("%s", fmt::format("{:>10} {:>10.1f} {:>7.0f}% {:>10.4f}\n", e.step, e.stats.mean_steps,
                                      100 * e.stats.success_rate, e.stats.mean_abs_d).c_str());
      }
    }
    if (!a.out.empty()) std::printf("model written to %s\n", a.out.c_str());
  }
  return kExitOk;
}

CommandRegistrar train_command("train", [](CLI::App& app, CliContext& ctx) {
  auto a = std::make_shared<TrainArgs>();
  CLI::App* sub = app.add_subcommand("train", "Train a DQN agent with a reward spec and evaluate it");
  sub->add_option("file", a->file, "Reward spec file (.rwd); '-' reads stdin")->required();
  sub->add_option("--config", a->config_file, "DQN config JSON (fields of docs/dqn.md)");
  sub->add_option("--steps", a->steps, "Training steps (default 200000)");
  sub->add_option("--seed", a->seed, "Training seed (default 0)");
  sub->add_flag("--double-dqn", a->double_dqn, "Use the double-DQN target");
  sub->add_option("--frame-stack", a->frame_stack, "Feed the last K observations, oldest first (1-8; default 1)");
  sub->add_option("--eval-at", a->eval_at, "Also evaluate greedily after these training steps, comma-separated")
      ->delimiter(',');
  a->env.Add(*sub);
  sub->add_option("--eval-tracks", a->eval_tracks, "Evaluation tracks N (seeds s0..s0+N-1)");
  sub->add_option("--eval-seed", a->eval_seed, "First evaluation track seed s0");
  sub->add_option("--eval-speed", a->eval_speed, "Evaluate at this speed instead of the training speed, m/s");
  sub->add_option("--threads", a->threads, "Evaluation threads (0 = all cores); results do not depend on it");
  sub->add_option("--out", a->out, "Write the trained model here");
  sub->add_option("--curve", a->curve, "Write the learning curve (.csv, or .json)");
  sub->add_flag("--json", a->json, "Machine-readable output");
  sub->callback([a, &ctx] { ctx.exit_code = RunTrain(*a); });
});

}  // namespace
}  // namespace ra::cli
