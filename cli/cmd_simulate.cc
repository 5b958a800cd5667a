// `rewardaudit simulate`: one episode of a reference policy on a seeded track.
#include <cstdio>
#include <memory>
#include <string>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "baselines/reference_policies.h"
#include "cli/cli_io.h"
#include "cli/command_registry.h"
#include "cli/env_options.h"
#include "cli/spec_files.h"
#include "sim/episode.h"

namespace ra::cli {
namespace {

struct SimulateArgs {
  std::uint64_t seed = 0;
  std::string policy = "pure-pursuit";
  EnvOptions env;
  std::string trace_path;
  std::string reward_path;
  bool json = false;
};

int RunSimulate(const SimulateArgs& a) {
  auto config = a.env.Resolve();
  if (!config) {
    std::fprintf(stderr, "error: %s\n", config.error().message.c_str());
    return kExitUsage;
  }
  auto policy = baselines::MakeReferencePolicy(a.policy, a.seed);
  if (!policy) {
    std::fprintf(stderr, "error: %s\n", policy.error().message.c_str());
    return kExitUsage;
  }
  std::shared_ptr<const reward::CompiledReward> reward;
  if (!a.reward_path.empty()) {
    auto spec = LoadSpec(a.reward_path);
    if (!spec) return kExitFailure;
    reward = spec->reward;
  }
  sim::LaneEnv env = sim::LaneEnv::ForSeed(a.seed, *config, reward);
  const sim::EpisodeResult r =
      sim::RunEpisode(env, **policy, {.record_trace = !a.trace_path.empty()});
  if (!a.trace_path.empty()) {
    if (auto w = WriteFile(a.trace_path, sim::TraceToCsv(r.trace)); !w) {
      std::fprintf(stderr, "error: %s\n", w.error().message.c_str());
      return kExitFailure;
    }
  }
  if (a.json) {
    nlohmann::json j = {{"seed", a.seed},
                        {"policy", a.policy},
                        {"steps", r.steps},
                        {"steps_taken", r.steps_taken},
                        {"off_track", r.off_track},
                        {"truncated", r.truncated},
                        {"mean_abs_d", r.mean_abs_d},
                        {"mean_abs_psi", r.mean_abs_psi},
                        {"env", sim::ToJson(*config)}};
    if (reward) {
      j["reward"] = SpecName(a.reward_path);
      j["return"] = r.total_reward;
    }
    std::printf("%s\n", j.dump(2).c_str());
  } else {
    std::printf("%s", fmt::format("seed {}  policy {}\n"
                                  "steps        {} / {}\n"
                                  "left lane    {}\n"
                                  "mean |d|     {:.4f} m\n"
                                  "mean |psi|   {:.4f} rad\n",
                                  a.seed, a.policy, r.steps, config->max_steps,
                                  r.off_track ? "yes" : "no", r.mean_abs_d, r.mean_abs_psi)
                          .c_str());
    if (reward) {
      std::printf("%s", fmt::format("return       {:.4f}  ({})\n", r.total_reward, SpecName(a.reward_path)).c_str());
    }
  }
  return kExitOk;
}

CommandRegistrar simulate_command("simulate", [](CLI::App& app, CliContext& ctx) {
  auto args = std::make_shared<SimulateArgs>();
  CLI::App* sub = app.add_subcommand("simulate", "Run one episode of a reference policy");
  sub->add_option("--seed", args->seed, "Track seed")->required();
  sub->add_option("--policy", args->policy, "hold | pure-pursuit | random")
      ->check(CLI::IsMember({"hold", "pure-pursuit", "random"}));
  args->env.Add(*sub);
  sub->add_option("--trace", args->trace_path, "Write the per-step trace as CSV");
  sub->add_option("--reward", args->reward_path, "Score the episode with this reward spec (.rwd)");
  sub->add_flag("--json", args->json, "Machine-readable output");
  sub->callback([args, &ctx] { ctx.exit_code = RunSimulate(*args); });
});

}  // namespace
}  // namespace ra::cli
