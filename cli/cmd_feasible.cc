// `rewardaudit feasible`: is a seeded track drivable to distance D? (OMPL SST, docs/references.md)
#include <cstdio>
#include <memory>
#include <optional>
#include <string>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "baselines/ompl_feasibility.h"
#include "cli/command_registry.h"
#include "cli/env_options.h"
#include "sim/track.h"

namespace ra::cli {
namespace {

struct FeasibleArgs {
  std::uint64_t seed = 0;
  baselines::FeasibilityConfig config;
  EnvOptions env;
  bool json = false;
};

int RunFeasible(const FeasibleArgs& a) {
  auto env = a.env.Resolve();
  if (!env) {
    std::fprintf(stderr, "error: %s\n", Describe(env.error()).c_str());
    return kExitUsage;
  }
  if (auto v = a.config.Validate(); !v) {
    std::fprintf(stderr, "error: %s\n", Describe(v.error()).c_str());
    return kExitUsage;
  }
  auto track = std::make_shared<const sim::Track>(sim::Track::Generate(a.seed, *env));
  const auto checked = baselines::CheckFeasibility(track, *env, a.config);
  if (!checked) {
    std::fprintf(stderr, "error: %s\n", Describe(checked.error()).c_str());
    return kExitFailure;
  }
  const baselines::FeasibilityResult& r = *checked;
  if (a.json) {
    nlohmann::json j = baselines::ToJson(r);
    j["seed"] = a.seed;
    j["config"] = baselines::ToJson(a.config);
    j["env"] = sim::ToJson(*env);
    std::printf("%s\n", j.dump(2).c_str());
  } else {
    std::printf("%s", fmt::format("seed {}  distance {} m\n"
                                  "feasible     {}\n"
                                  "status       {} ({})\n"
                                  "reached      {:.1f} m\n"
                                  "time         {:.3f} s, {} tree states\n",
                                  a.seed, a.config.distance, r.feasible ? "yes" : "no",
                                  baselines::FeasibilityStatusName(r.status), r.detail,
                                  r.reached_s, r.time_s, r.tree_states)
                          .c_str());
  }
  return r.feasible ? kExitOk : kExitFailure;
}

CommandRegistrar feasible_command("feasible", [](CLI::App& app, CliContext& ctx) {
  auto args = std::make_shared<FeasibleArgs>();
  CLI::App* sub = app.add_subcommand("feasible", "Sampling-based (OMPL SST) drivability check");
  sub->add_option("--seed", args->seed, "Track seed")->required();
  sub->add_option("--distance", args->config.distance, "Arc length to reach, m");
  sub->add_option("--time-limit", args->config.time_limit_s, "Planner time limit, s");
  sub->add_option("--planner-seed", args->config.seed, "Sampler seed");
  args->env.Add(*sub);
  sub->add_flag("--json", args->json, "Machine-readable output");
  sub->callback([args, &ctx] { ctx.exit_code = RunFeasible(*args); });
});

}  // namespace
}  // namespace ra::cli
