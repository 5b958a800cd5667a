#include "sim/pure_pursuit.h"

#include <algorithm>
#include <cmath>

#include "sim/angles.h"

namespace ra::sim {

int NearestSteeringAction(double delta, double wanted, const EnvConfig& config) {
  int best = kHoldAction;
  double best_gap = std::abs(delta - wanted);
  for (int a = 0; a < kNumActions; ++a) {
    const double next = std::clamp(delta + kActionSign[static_cast<std::size_t>(a)] * config.steer_step,
                                   -config.delta_max, config.delta_max);
    const double gap = std::abs(next - wanted);
    if (gap < best_gap - 1e-12) {
      best = a;
      best_gap = gap;
    }
  }
  return best;
}

double PurePursuitSteering(const LaneEnv& env, double lookahead) {
  const EnvConfig& c = env.config();
  const EnvState& s = env.state();
  const double ahead = lookahead > 0 ? lookahead : std::max(6.0, 0.8 * c.speed);
  const TrackPoint target = env.track().At(s.s + ahead);
  const double dx = target.x - s.x, dy = target.y - s.y;
  const double dist = std::max(std::hypot(dx, dy), 1e-6);
  const double alpha = WrapAngle(std::atan2(dy, dx) - s.theta);
  return std::atan(2.0 * (c.lf + c.lr) * std::sin(alpha) / dist);
}

}  // namespace ra::sim
