#include "baselines/reference_policies.h"

#include "sim/pure_pursuit.h"

namespace ra::baselines {

void RandomPolicy::BeginEpisode(const sim::LaneEnv& env) {
  rng_ = Rng(MixSeed(seed_, env.track().seed()));
}

double PurePursuitPolicy::WantedSteering(const sim::LaneEnv& env) const {
  return sim::PurePursuitSteering(env, lookahead_);
}

int PurePursuitPolicy::Act(const sim::LaneEnv& env) { return sim::PurePursuitAction(env, lookahead_); }

std::vector<sim::NamedPolicy> StandardReferences() {
  return {{"hold", [] { return std::make_unique<HoldPolicy>(); }},
          {"pure-pursuit", [] { return std::make_unique<PurePursuitPolicy>(); }}};
}

Result<std::unique_ptr<sim::Policy>> MakeReferencePolicy(const std::string& name,
                                                          std::uint64_t seed) {
  if (name == "hold") return std::make_unique<HoldPolicy>();
  if (name == "pure-pursuit") return std::make_unique<PurePursuitPolicy>();
  if (name == "random") return std::make_unique<RandomPolicy>(seed);
  return MakeError(ErrorKind::kInvalidArgument, "unknown_policy",
                   "unknown policy '" + name + "' (expected hold, pure-pursuit or random)");
}

}  // namespace ra::baselines
