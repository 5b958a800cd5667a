// `rewardaudit act MODEL --obs v1,...,v10`: the Q-values and greedy action of a saved DQN
// model for one observation [|d|, psi, psi*_1 .. psi*_8] (paper Eq. 1) — or, for a model
// trained with frame_stack K, for the K frames that make up its input (oldest first).
#include <charconv>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "cli/command_registry.h"
#include "dqn/checkpoint.h"
#include "dqn/dqn_policy.h"

namespace ra::cli {
namespace {

struct ActArgs {
  std::string model;
  std::string obs;
  bool json = false;
};

constexpr const char* kActionNames[] = {"steer +", "hold", "steer -"};

Result<std::vector<double>> ParseList(const std::string& text) {
  std::vector<double> out;
  std::size_t pos = 0;
  while (pos <= text.size()) {
    const std::size_t end = std::min(text.find(',', pos), text.size());
    std::string item = text.substr(pos, end - pos);
    while (!item.empty() && item.front() == ' ') item.erase(item.begin());
    while (!item.empty() && item.back() == ' ') item.pop_back();
    double v = 0;
    const auto [ptr, ec] = std::from_chars(item.data(), item.data() + item.size(), v);
    if (item.empty() || ec != std::errc() || ptr != item.data() + item.size()) {
      return MakeError(ErrorKind::kInvalidArgument, "bad_observation",
                       "--obs: '" + item + "' is not a number");
    }
    out.push_back(v);
    pos = end + 1;
  }
  return out;
}

int RunAct(const ActArgs& a) {
  auto obs = ParseList(a.obs);
  if (!obs) {
    std::fprintf(stderr, "error: %s\n", obs.error().message.c_str());
    return kExitUsage;
  }
  auto cp = dqn::LoadCheckpoint(a.model);
  if (!cp) {
    std::fprintf(stderr, "error: %s\n", cp.error().message.c_str());
    return kExitFailure;
  }
  auto r = dqn::Act(cp->network, *obs);
  if (!r) {
    std::fprintf(stderr, "error: %s\n", r.error().message.c_str());
    return kExitUsage;
  }
  if (a.json) {
    std::printf("%s\n", dqn::ToJson(*r).dump(2).c_str());
  } else {
    for (int i = 0; i < 3; ++i) {
      std::printf("%s", fmt::format("Q[{}] {:<8} {:>12.6f}{}\n", i, kActionNames[i],
                                    r->q[static_cast<std::size_t>(i)], i == r->action ? "  <- action" : "")
                            .c_str());
    }
  }
  return kExitOk;
}

CommandRegistrar act_command("act", [](CLI::App& app, CliContext& ctx) {
  auto a = std::make_shared<ActArgs>();
  CLI::App* sub = app.add_subcommand("act", "Q-values and action of a trained DQN model for one observation");
  sub->add_option("model", a->model, "Model file written by `train --out`")->required();
  sub->add_option("--obs", a->obs, "The model's inputs, comma-separated: |d|,psi,psi*1..psi*8 (then delta for an observe_steering model); a frame_stack K model takes K such frames, oldest first")->required();
  sub->add_flag("--json", a->json, "Machine-readable output");
  sub->callback([a, &ctx] { ctx.exit_code = RunAct(*a); });
});

}  // namespace
}  // namespace ra::cli
