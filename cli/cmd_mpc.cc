// `rewardaudit mpc`: the optimal-control reference on one seeded track (docs/references.md).
#include <cstdio>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "baselines/mpc.h"
#include "cli/cli_io.h"
#include "cli/command_registry.h"
#include "cli/env_options.h"
#include "cli/mpc_inputs.h"
#include "sim/track.h"

namespace ra::cli {
namespace {

struct MpcArgs {
  std::uint64_t seed = 0;
  std::string mode = "full";
  std::optional<int> horizon;
  std::string objective = "tracking";
  std::vector<std::string> rewards;
  std::string config_file;
  std::optional<double> time_limit;
  bool quantize = false;
  EnvOptions env;
  std::string trace_path;
  bool json = false;
};

Result<baselines::MpcConfig> ResolveConfig(const MpcArgs& a) {
  baselines::MpcConfig c;
  if (!a.config_file.empty()) {
    RA_ASSIGN_OR_RETURN(auto text, ReadInput(a.config_file));
    const auto j = nlohmann::json::parse(text, nullptr, false);
    if (j.is_discarded()) return MakeError(ErrorKind::kParse, "bad_json", a.config_file + ": not valid JSON");
    auto parsed = baselines::MpcConfigFromJson(j);
    if (!parsed) return parsed;
    c = *parsed;
  }
  c.mode = a.mode == "receding" ? baselines::MpcMode::kReceding : baselines::MpcMode::kFull;
  c.objective = a.objective == "reward" ? baselines::MpcObjective::kReward
                                        : baselines::MpcObjective::kTracking;
  if (a.horizon) c.horizon = *a.horizon;
  if (a.time_limit) c.time_limit_s = *a.time_limit;
  if (a.quantize) c.quantize = true;
  RA_TRY(c.Validate());
  return c;
}

void PrintHuman(const baselines::MpcResult& r, const MpcArgs& a, int max_steps) {
  std::printf("%s", fmt::format("seed {}  mode {}  objective {}\n"
                                "status        {} ({})\n"
                                "iterations    {} in {} solve(s), {:.3f} s in Ipopt\n"
                                "steps in lane {} / {}\n"
                                "tracking cost {:.6g}\n",
                                a.seed, a.mode, a.objective, solvers::SolveStatusName(r.status),
                                r.reason, r.iterations, r.solves, r.solve_s, r.steps_in_lane,
                                max_steps, r.tracking_cost)
                        .c_str());
  for (const auto& [name, value] : r.returns) {
    std::printf("%s", fmt::format("return {:<8} {:.6g}\n", name, value).c_str());
  }
}

int RunMpc(const MpcArgs& a) {
  auto env = a.env.Resolve();
  if (!env) {
    std::fprintf(stderr, "error: %s\n", Describe(env.error()).c_str());
    return kExitUsage;
  }
  auto config = ResolveConfig(a);
  if (!config) {
    std::fprintf(stderr, "error: %s\n", Describe(config.error()).c_str());
    return kExitUsage;
  }
  if (config->objective == baselines::MpcObjective::kReward && a.rewards.empty()) {
    std::fprintf(stderr, "error: --objective reward needs --reward FILE\n");
    return kExitUsage;
  }
  auto rewards = LoadRewards(a.rewards, config->smooth_epsilon);
  if (!rewards) {
    std::fprintf(stderr, "error: %s\n", Describe(rewards.error()).c_str());
    return kExitUsage;
  }
  baselines::MpcProblem problem;
  problem.track = std::make_shared<const sim::Track>(sim::Track::Generate(a.seed, *env));
  problem.env = *env;
  if (!rewards->empty()) problem.objective_reward = rewards->front().reward;
  for (const NamedReward& r : *rewards) problem.candidates.push_back({r.name, r.reward});
  auto result = baselines::SolveMpc(problem, *config);
  if (!result) {
    std::fprintf(stderr, "error: %s\n", Describe(result.error()).c_str());
    return result.error().kind == ErrorKind::kInvalidArgument ? kExitUsage : kExitFailure;
  }
  if (!a.trace_path.empty()) {
    if (auto w = WriteFile(a.trace_path, baselines::MpcTrajectoryToCsv(result->trajectory)); !w) {
      std::fprintf(stderr, "error: %s\n", Describe(w.error()).c_str());
      return kExitFailure;
    }
  }
  if (a.json) {
    nlohmann::json j = baselines::ToJson(*result);
    j["seed"] = a.seed;
    j["config"] = baselines::ToJson(*config);
    j["env"] = sim::ToJson(*env);
    std::printf("%s\n", j.dump(2).c_str());
  } else {
    PrintHuman(*result, a, env->max_steps);
  }
  return solvers::Converged(result->status) ? kExitOk : kExitFailure;
}

CommandRegistrar mpc_command("mpc", [](CLI::App& app, CliContext& ctx) {
  auto args = std::make_shared<MpcArgs>();
  CLI::App* sub = app.add_subcommand("mpc", "Optimal-control (Ipopt MPC) reference on one track");
  sub->add_option("--seed", args->seed, "Track seed")->required();
  sub->add_option("--mode", args->mode, "full | receding")->check(CLI::IsMember({"full", "receding"}));
  sub->add_option("--horizon", args->horizon, "Receding horizon H, steps");
  sub->add_option("--objective", args->objective, "tracking | reward")
      ->check(CLI::IsMember({"tracking", "reward"}));
  sub->add_option("--reward", args->rewards,
                  "Reward spec file(s): the first is maximised by --objective reward; all are "
                  "scored along the trajectory");
  sub->add_option("--mpc-config", args->config_file, "MPC config JSON (fields of docs/references.md)");
  sub->add_option("--time-limit", args->time_limit, "Time limit per NLP solve, s");
  sub->add_flag("--quantize", args->quantize, "Receding: drive the nearest discrete action");
  args->env.Add(*sub);
  sub->add_option("--trace", args->trace_path, "Write the trajectory as CSV");
  sub->add_flag("--json", args->json, "Machine-readable output");
  sub->callback([args, &ctx] { ctx.exit_code = RunMpc(*args); });
});

}  // namespace
}  // namespace ra::cli
