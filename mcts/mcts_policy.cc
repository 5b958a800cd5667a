#include "mcts/mcts_policy.h"

#include "common/rng.h"

namespace ra::mcts {

void MctsPolicy::BeginEpisode(const sim::LaneEnv& env) {
  planner_.BeginEpisode(env, MixSeed(config_.seed, env.track().seed()));
  captured_.reset();
}

int MctsPolicy::Act(const sim::LaneEnv& env) {
  if (env.state().t != capture_at_) return planner_.Decide(env);
  planner_.Search(env);
  captured_ = nlohmann::json{{"step", env.state().t},
                             {"chosen_action", planner_.BestAction()},
                             {"nodes", planner_.tree().ToJson()}};
  return planner_.Commit();  // same search as without capture: same choice
}

}  // namespace ra::mcts
