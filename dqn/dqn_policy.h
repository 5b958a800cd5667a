// Using a trained network: the inference call (observation -> Q-values and greedy action)
// the CLI's `act` and the service's POST /v1/models/{id}/act use, the greedy sim::Policy,
// and evaluation on the audit's tracks with the same metrics and code path as the MCTS
// rows (sim::RunEpisodes + sim::Summarize), so DQN and MCTS rows share one table.
#pragma once

#include <array>
#include <memory>
#include <span>
#include <string>

#include <nlohmann/json.hpp>

#include "common/error.h"
#include "common/run_control.h"
#include "dqn/agent_input.h"
#include "dqn/frame_stack.h"
#include "dqn/mlp.h"
#include "reward/reward_fn.h"
#include "sim/evaluation.h"
#include "sim/lane_env.h"
#include "sim/policy.h"

namespace ra::dqn {

struct ActResult {
  std::array<float, sim::kNumActions> q{};  // Q(s, a) per action index (0:+steer, 1:hold, 2:−steer)
  int action = 0;                           // argmax (first on ties)
};

// `input` has net.InputSize() floats (agent_input.h); the network ends in kNumActions.
ActResult Act(const Mlp& net, std::span<const float> input, ActWorkspace& ws);

// Validated entry point for untrusted input: exactly net.InputSize() finite numbers — the
// network's whole input (agent_input.h): frame_stack frames, oldest first, each the 10
// observations, then δ for a network trained with observe_steering. A frame-stacked model
// is memoryless to the caller: it sends the k frames itself.
Result<ActResult> Act(const Mlp& net, std::span<const double> input);

nlohmann::json ToJson(const ActResult& result);

// Greedy policy of a shared, immutable network; cheap to create per episode. For a
// frame-stacked network it keeps the last k frames of the episode exactly as training
// did: BeginEpisode (or the first Act) fills the stack with the current observation, every
// later Act pushes the new one. So it must see every step of an episode, in order.
class DqnPolicy : public sim::Policy {
 public:
  explicit DqnPolicy(std::shared_ptr<const Mlp> net);
  void BeginEpisode(const sim::LaneEnv& env) override;
  int Act(const sim::LaneEnv& env) override;

  // The input the last Act() fed the network (for tests).
  std::span<const float> last_input() const { return stack_.view(); }

 private:
  std::span<const float> Frame(const sim::LaneEnv& env);

  std::shared_ptr<const Mlp> net_;
  AgentInputShape shape_;
  ActWorkspace ws_;
  AgentInput frame_{};
  FrameStack stack_;
  bool fresh_ = false;  // the stack holds the episode's first observation, not yet acted on
  bool begun_ = false;  // the stack holds frames of the current episode
};

// Greedy episodes on plan.seed0 … plan.seed0 + plan.tracks − 1, scored with `reward`
// (may be null: returns are 0). The seeds must lie below 2⁶³, the training tracks' range
// (seeds.h). wall_s of the row is the elapsed time of the evaluation.
Result<sim::PolicyStats> Evaluate(std::shared_ptr<const Mlp> net, std::string name,
                                  std::shared_ptr<const reward::RewardFn> reward,
                                  const sim::EvaluationPlan& plan, const RunControl& control = {});

}  // namespace ra::dqn
