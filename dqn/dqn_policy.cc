#include "dqn/dqn_policy.h"

#include <chrono>
#include <cmath>

#include "common/check.h"
#include "dqn/seeds.h"

namespace ra::dqn {

namespace {

bool IsAgentNetwork(const Mlp& net) {
  return ShapeOfInputSize(net.InputSize()).has_value() && net.OutputSize() == sim::kNumActions;
}

const Mlp& CheckedAgentNetwork(const std::shared_ptr<const Mlp>& net) {
  RA_CHECK(net != nullptr && IsAgentNetwork(*net));
  return *net;
}

AgentInputShape ShapeOf(const Mlp& net) {
  const auto shape = ShapeOfInputSize(net.InputSize());
  RA_CHECK(shape.has_value());
  return *shape;
}

std::string DescribeInput(const AgentInputShape& shape) {
  const std::string frame = shape.observe_steering ? "[|d|, psi, psi*1 ... psi*8, delta]"
                                                   : "[|d|, psi, psi*1 ... psi*8]";
  if (shape.frame_stack == 1) return std::to_string(shape.Size()) + " numbers " + frame;
  return std::to_string(shape.Size()) + " numbers: " + std::to_string(shape.frame_stack) +
         " frames " + frame + ", oldest first";
}

}  // namespace

ActResult Act(const Mlp& net, std::span<const float> input, ActWorkspace& ws) {
  RA_CHECK(IsAgentNetwork(net) && static_cast<int>(input.size()) == net.InputSize());
  const std::span<const float> q = ForwardOne(net, input, ws);
  ActResult r;
  for (int a = 0; a < sim::kNumActions; ++a) r.q[static_cast<std::size_t>(a)] = q[a];
  r.action = ArgMax(r.q.data(), sim::kNumActions);
  return r;
}

Result<ActResult> Act(const Mlp& net, std::span<const double> input) {
  RA_CHECK(IsAgentNetwork(net));
  const auto want = static_cast<std::size_t>(net.InputSize());
  if (input.size() != want) {
    return MakeError(ErrorKind::kInvalidArgument, "bad_observation",
                     "this model takes " + DescribeInput(ShapeOf(net)) + ", got " +
                         std::to_string(input.size()));
  }
  std::array<float, kMaxAgentInputSize> x{};
  for (std::size_t i = 0; i < want; ++i) {
    if (!std::isfinite(input[i])) {
      return MakeError(ErrorKind::kInvalidArgument, "bad_observation",
                       "observation entry " + std::to_string(i) + " is not a finite number");
    }
    x[i] = static_cast<float>(input[i]);
  }
  ActWorkspace ws;
  return Act(net, std::span<const float>(x.data(), want), ws);
}

nlohmann::json ToJson(const ActResult& r) {
  return {{"q", std::vector<float>(r.q.begin(), r.q.end())}, {"action", r.action}};
}

DqnPolicy::DqnPolicy(std::shared_ptr<const Mlp> net)
    : net_(std::move(net)), shape_(ShapeOf(CheckedAgentNetwork(net_))), stack_(shape_) {
  ws_.Resize(*net_);
}

std::span<const float> DqnPolicy::Frame(const sim::LaneEnv& env) {
  return FillAgentInput(env.Observe(), env.state().delta, shape_.observe_steering, frame_);
}

void DqnPolicy::BeginEpisode(const sim::LaneEnv& env) {
  stack_.Reset(Frame(env));
  fresh_ = true;
  begun_ = true;
}

int DqnPolicy::Act(const sim::LaneEnv& env) {
  if (!begun_) {
    BeginEpisode(env);  // used without BeginEpisode: the first call starts the history
  }
  if (!fresh_) stack_.Push(Frame(env));
  fresh_ = false;
  return dqn::Act(*net_, stack_.view(), ws_).action;
}

Result<sim::PolicyStats> Evaluate(std::shared_ptr<const Mlp> net, std::string name,
                                  std::shared_ptr<const reward::RewardFn> reward,
                                  const sim::EvaluationPlan& plan, const RunControl& control) {
  if (!net || !IsAgentNetwork(*net)) {
    return MakeError(ErrorKind::kInvalidArgument, "bad_network",
                     "the network must map 1 to 8 frames of 10 observations (11 with the steering angle) to 3 Q-values");
  }
  if (plan.tracks < 1) return FieldError("tracks", "must be >= 1");
  if (!IsEvaluationSeedRange(plan.seed0, static_cast<std::uint64_t>(plan.tracks))) {
    return FieldError("seed0", "evaluation seeds must lie below 2^63 (training tracks use the top bit)");
  }
  RA_TRY(plan.env.Validate());
  const auto start = std::chrono::steady_clock::now();
  RA_ASSIGN_OR_RETURN(auto episodes, sim::RunEpisodes([net] { return std::make_unique<DqnPolicy>(net); },
                                   std::move(reward), plan, control));
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return sim::Summarize(std::move(name), episodes, wall);
}

}  // namespace ra::dqn
