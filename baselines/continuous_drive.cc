#include "baselines/continuous_drive.h"

#include <algorithm>
#include <cmath>

#include "sim/angles.h"
#include "sim/bicycle.h"

namespace ra::baselines {

double EpisodeEndS(const sim::Track& track, const sim::EnvConfig& config) {
  // Same formula as sim::LaneEnv's constructor.
  return track.length() - 8.0 * config.lookahead - track.spacing();
}

ContinuousDrive::ContinuousDrive(const sim::LaneEnv& env)
    : env_(env.Clone()), end_s_(EpisodeEndS(env.track(), env.config())) {
  steps_in_lane_ = env_.state().t;
}

void ContinuousDrive::Step(double ddelta) {
  const sim::EnvConfig& c = env_.config();
  sim::EnvState s = env_.state();
  if (s.truncated) return;
  ddelta = std::clamp(ddelta, -c.steer_step, c.steer_step);
  const double delta = std::clamp(s.delta + ddelta, -c.delta_max, c.delta_max);
  const sim::BicycleParams params{c.speed, c.lf, c.lr, c.dt};
  if (delta != s.delta) {
    s.delta = delta;
    s.beta = sim::SideSlip(delta, params);
    s.sin_beta = std::sin(s.beta);
    s.cos_beta = std::cos(s.beta);
  }
  const sim::BicycleState<double> next = sim::BicycleStepFromSlip(
      sim::BicycleState<double>{s.x, s.y, s.theta}, s.beta, s.sin_beta, params);
  s.x = next.x;
  s.y = next.y;
  s.theta = next.theta;
  s.cos_theta = std::cos(s.theta);
  s.sin_theta = std::sin(s.theta);
  const sim::Projection proj = env_.track().Project(s.x, s.y, s.proj_index);
  last_progress_ = proj.s - s.s;
  last_ddelta_ = ddelta;
  s.s = proj.s;
  s.d = proj.d;
  s.psi = sim::WrapAngle(s.theta - proj.theta);
  s.kappa = proj.kappa;
  s.proj_index = proj.index;
  s.t += 1;
  s.terminated = std::abs(s.d) > c.lane_half_width;
  s.truncated = !s.terminated && (s.t >= c.max_steps || s.s >= end_s_);
  if (s.terminated) left_lane_ = true;
  if (!left_lane_) steps_in_lane_ = s.t;
  // A guess drives on after leaving the lane, but never past the episode's end.
  if (s.terminated && (s.t >= c.max_steps || s.s >= end_s_)) s.truncated = true;
  env_.Restore(s);
}

reward::StepVars ContinuousDrive::Vars() const {
  reward::StepVars v = env_.CurrentVars(last_ddelta_, last_progress_);
  const sim::Observation obs = env_.Observe();
  std::copy(obs.begin() + 2, obs.end(), &v[reward::Var::kLook1]);
  return v;
}

}  // namespace ra::baselines
