#include "baselines/reference_policies.h"

#include <algorithm>
#include <cmath>

#include "sim/angles.h"

namespace ra::baselines {

void RandomPolicy::BeginEpisode(const sim::LaneEnv& env) {
  rng_ = Rng(MixSeed(seed_, env.track().seed()));
}

int NearestSteeringAction(double delta, double wanted, const sim::EnvConfig& config) {
  int best = sim::kHoldAction;
  double best_gap = std::abs(delta - wanted);
  for (int a = 0; a < sim::kNumActions; ++a) {
    const double next = std::clamp(delta + sim::kActionSign[static_cast<std::size_t>(a)] *
                                               config.steer_step,
                                   -config.delta_max, config.delta_max);
    const double gap = std::abs(next - wanted);
    if (gap < best_gap - 1e-12) {
      best = a;
      best_gap = gap;
    }
  }
  return best;
}

double PurePursuitPolicy::WantedSteering(const sim::LaneEnv& env) const {
  const sim::EnvConfig& c = env.config();
  const sim::EnvState& s = env.state();
  const double ahead = lookahead_ > 0 ? lookahead_ : std::max(6.0, 0.8 * c.speed);
  const sim::TrackPoint target = env.track().At(s.s + ahead);
  const double dx = target.x - s.x, dy = target.y - s.y;
  const double dist = std::max(std::hypot(dx, dy), 1e-6);
  const double alpha = sim::WrapAngle(std::atan2(dy, dx) - s.theta);
  return std::atan(2.0 * (c.lf + c.lr) * std::sin(alpha) / dist);
}

int PurePursuitPolicy::Act(const sim::LaneEnv& env) {
  return NearestSteeringAction(env.state().delta, WantedSteering(env), env.config());
}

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
