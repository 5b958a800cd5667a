#include "dqn/dqn_policy.h"

#include <chrono>
#include <cmath>

#include "common/check.h"
#include "dqn/seeds.h"

namespace ra::dqn {

ActResult Act(const Mlp& net, const sim::Observation& obs, ActWorkspace& ws) {
  RA_CHECK(net.InputSize() == sim::kObsSize && net.OutputSize() == sim::kNumActions);
  std::array<float, sim::kObsSize> x;
  for (std::size_t i = 0; i < x.size(); ++i) x[i] = static_cast<float>(obs[i]);
  const std::span<const float> q = ForwardOne(net, x, ws);
  ActResult r;
  for (int a = 0; a < sim::kNumActions; ++a) r.q[static_cast<std::size_t>(a)] = q[a];
  r.action = ArgMax(r.q.data(), sim::kNumActions);
  return r;
}

Result<ActResult> Act(const Mlp& net, std::span<const double> obs) {
  if (obs.size() != static_cast<std::size_t>(sim::kObsSize)) {
    return MakeError(ErrorKind::kInvalidArgument, "bad_observation",
                     "an observation has " + std::to_string(sim::kObsSize) + " numbers, got " +
                         std::to_string(obs.size()));
  }
  sim::Observation o;
  for (std::size_t i = 0; i < o.size(); ++i) {
    if (!std::isfinite(obs[i])) {
      return MakeError(ErrorKind::kInvalidArgument, "bad_observation",
                       "observation entry " + std::to_string(i) + " is not a finite number");
    }
    o[i] = obs[i];
  }
  ActWorkspace ws;
  return Act(net, o, ws);
}

nlohmann::json ToJson(const ActResult& r) {
  return {{"q", std::vector<float>(r.q.begin(), r.q.end())}, {"action", r.action}};
}

DqnPolicy::DqnPolicy(std::shared_ptr<const Mlp> net) : net_(std::move(net)) {
  RA_CHECK(net_ != nullptr);
  ws_.Resize(*net_);
}

int DqnPolicy::Act(const sim::LaneEnv& env) { return dqn::Act(*net_, env.Observe(), ws_).action; }

Result<sim::PolicyStats> Evaluate(std::shared_ptr<const Mlp> net, std::string name,
                                  std::shared_ptr<const reward::RewardFn> reward,
                                  const sim::EvaluationPlan& plan, const RunControl& control) {
  if (!net || net->InputSize() != sim::kObsSize || net->OutputSize() != sim::kNumActions) {
    return MakeError(ErrorKind::kInvalidArgument, "bad_network",
                     "the network must map 10 observations to 3 Q-values");
  }
  if (plan.tracks < 1) return FieldError("tracks", "must be >= 1");
  if (!IsEvaluationSeedRange(plan.seed0, static_cast<std::uint64_t>(plan.tracks))) {
    return FieldError("seed0", "evaluation seeds must lie below 2^63 (training tracks use the top bit)");
  }
  if (auto v = plan.env.Validate(); !v) return std::unexpected(v.error());
  const auto start = std::chrono::steady_clock::now();
  auto episodes = sim::RunEpisodes([net] { return std::make_unique<DqnPolicy>(net); },
                                   std::move(reward), plan, control);
  if (!episodes) return std::unexpected(episodes.error());
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return sim::Summarize(std::move(name), *episodes, wall);
}

}  // namespace ra::dqn
