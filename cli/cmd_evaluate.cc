// `rewardaudit evaluate MODEL`: the greedy policy of a saved DQN model on the audit's
// evaluation tracks, with the same metrics as a ranking row (docs/mcts.md, docs/dqn.md).
#include <cstdio>
#include <memory>
#include <string>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "cli/cli_io.h"
#include "cli/command_registry.h"
#include "cli/env_options.h"
#include "cli/progress_bar.h"
#include "cli/spec_files.h"
#include "dqn/checkpoint.h"
#include "dqn/dqn_policy.h"
#include "reward/compiled_reward.h"

namespace ra::cli {
namespace {

struct EvaluateArgs {
  std::string model;
  int tracks = 100;
  std::uint64_t seed0 = 0;
  EnvOptions env;
  std::string reward_file;  // score returns with this spec instead of the model's own
  int threads = 0;
  bool json = false;
};

int RunEvaluate(const EvaluateArgs& a) {
  auto cp = dqn::LoadCheckpoint(a.model);
  if (!cp) {
    std::fprintf(stderr, "error: %s\n", cp.error().message.c_str());
    return kExitFailure;
  }
  // The environment the model was trained in, unless flags say otherwise.
  sim::EvaluationPlan plan;
  plan.env = cp->config.env;
  if (!a.env.env_file.empty()) {
    auto env = a.env.Resolve();
    if (!env) {
      std::fprintf(stderr, "error: %s\n", env.error().message.c_str());
      return kExitUsage;
    }
    plan.env = *env;
  }
  if (a.env.speed) plan.env.speed = *a.env.speed;
  if (a.env.max_steps) plan.env.max_steps = *a.env.max_steps;
  plan.tracks = a.tracks;
  plan.seed0 = a.seed0;
  plan.threads = a.threads;
  if (a.tracks < 1 || a.tracks > 10000) {
    std::fprintf(stderr, "error: --tracks must be in [1, 10000]\n");
    return kExitUsage;
  }

  std::shared_ptr<const reward::RewardFn> reward;
  std::string reward_name = cp->reward_name;
  if (!a.reward_file.empty()) {
    auto spec = LoadSpec(a.reward_file);
    if (!spec) return kExitFailure;
    reward = spec->reward;
    reward_name = spec->name;
  } else if (!cp->reward_source.empty()) {
    auto compiled = reward::Compile(cp->reward_source);
    if (!compiled) {
      std::fprintf(stderr, "error: %s: the stored reward no longer compiles: %s\n", a.model.c_str(),
                   compiled.error().message.c_str());
      return kExitFailure;
    }
    reward = std::make_shared<const reward::CompiledReward>(std::move(*compiled));
  }

  ProgressBar bar("evaluating");
  RunControl control;
  control.on_progress = bar.Callback();
  const std::string name = cp->reward_name.empty() ? "dqn" : "dqn:" + cp->reward_name;
  auto stats = dqn::Evaluate(std::make_shared<const dqn::Mlp>(std::move(cp->network)), name,
                             reward, plan, control);
  if (!stats) {
    std::fprintf(stderr, "error: %s\n", stats.error().message.c_str());
    return kExitUsage;
  }
  if (a.json) {
    nlohmann::json j = {{"model", a.model},
                        {"scored_with", reward ? nlohmann::json(reward_name) : nlohmann::json()},
                        {"evaluation", sim::ToJson(*stats)},
                        {"evaluation_plan", {{"seed0", plan.seed0},
                                             {"tracks", plan.tracks},
                                             {"env", sim::ToJson(plan.env)}}}};
    std::printf("%s\n", j.dump(2).c_str());
  } else {
    std::printf("%s", fmt::format("{} on {} tracks from seed {} at {} m/s:\n"
                                  "  mean steps   {:.1f}  95% CI [{:.1f}, {:.1f}]  median {:.0f}\n"
                                  "  success      {:.0f}%\n"
                                  "  mean |d|     {:.4f} m   mean |psi| {:.4f} rad\n"
                                  "  mean return  {:.3f}{}\n",
                                  name, plan.tracks, plan.seed0, plan.env.speed, stats->mean_steps,
                                  stats->ci95.lo, stats->ci95.hi, stats->median_steps,
                                  100 * stats->success_rate, stats->mean_abs_d, stats->mean_abs_psi,
                                  stats->mean_return, reward ? " (" + reward_name + ")" : " (no reward)")
                          .c_str());
  }
  return kExitOk;
}

CommandRegistrar evaluate_command("evaluate", [](CLI::App& app, CliContext& ctx) {
  auto a = std::make_shared<EvaluateArgs>();
  CLI::App* sub = app.add_subcommand("evaluate", "Evaluate a trained DQN model on seeded tracks");
  sub->add_option("model", a->model, "Model file written by `train --out`")->required();
  sub->add_option("--tracks", a->tracks, "Evaluation tracks N (seeds s0..s0+N-1)");
  sub->add_option("--seed", a->seed0, "First evaluation track seed s0");
  a->env.Add(*sub);
  sub->add_option("--reward", a->reward_file, "Score returns with this spec instead of the model's");
  sub->add_option("--threads", a->threads, "Worker threads (0 = all cores)");
  sub->add_flag("--json", a->json, "Machine-readable output");
  sub->callback([a, &ctx] { ctx.exit_code = RunEvaluate(*a); });
});

}  // namespace
}  // namespace ra::cli
