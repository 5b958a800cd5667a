#include "sim/lane_env.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "common/check.h"
#include "sim/angles.h"
#include "sim/bicycle.h"
#include "sim/fast_atan2.h"
#include "sim/track_project.h"

namespace ra::sim {

using reward::Var;

LaneEnv::LaneEnv(std::shared_ptr<const Track> track, const EnvConfig& config,
                 std::shared_ptr<const reward::RewardFn> reward)
    : track_(std::move(track)), config_(config) {
  RA_CHECK(track_ != nullptr);
  // Lookahead points must exist for every state of the episode.
  end_s_ = track_->length() - 8.0 * config_.lookahead - track_->spacing();
  set_reward(std::move(reward));
  Reset();
}

LaneEnv LaneEnv::ForSeed(std::uint64_t seed, const EnvConfig& config,
                         std::shared_ptr<const reward::RewardFn> reward) {
  return LaneEnv(std::make_shared<const Track>(Track::Generate(seed, config)), config,
                 std::move(reward));
}

void LaneEnv::set_reward(std::shared_ptr<const reward::RewardFn> reward) {
  reward_ = std::move(reward);
  needed_ = reward_ ? reward_->UsedVariables() : 0;
}

Observation LaneEnv::Reset() {
  const TrackPoint& p0 = track_->point(0);
  const StartState start = track_->start();
  state_ = EnvState{};
  state_.x = p0.x - std::sin(p0.theta) * start.offset;
  state_.y = p0.y + std::cos(p0.theta) * start.offset;
  state_.theta = p0.theta + start.heading;
  state_.cos_theta = std::cos(state_.theta);
  state_.sin_theta = std::sin(state_.theta);
  const Projection proj = track_->Project(state_.x, state_.y, 0);
  state_.s = proj.s;
  state_.d = proj.d;
  state_.psi = WrapAngle(state_.theta - proj.theta);
  state_.kappa = proj.kappa;
  state_.proj_index = proj.index;
  return Observe();
}

Observation LaneEnv::Reset(std::uint64_t seed) {
  if (track_->seed() != seed || track_->size() < 2) {
    *this = ForSeed(seed, config_, reward_);
  }
  return Reset();
}

[[gnu::always_inline]] inline const LaneEnv::SlipEntry& LaneEnv::Slip(double delta) {
  std::uint64_t bits;
  std::memcpy(&bits, &delta, sizeof bits);
  SlipEntry& e = slip_cache_[(bits * 0x9E3779B97F4A7C15ULL) >> (64 - kSlipCacheBits)];
  if (e.key == bits) [[likely]] return e;
  FillSlip(e, bits, delta);
  return e;
}

void LaneEnv::FillSlip(SlipEntry& e, std::uint64_t bits, double delta) const {
  const BicycleParams params{config_.speed, config_.lf, config_.lr, config_.dt};
  e.key = bits;
  e.beta = SideSlip(delta, params);
  e.sin_beta = std::sin(e.beta);
  e.cos_beta = std::cos(e.beta);
  const BicycleArc<double> arc = ArcFromSlip(e.sin_beta, params);
  e.half_turn = arc.half_turn;
  e.chord = arc.chord;
  e.cos_chord = std::cos(e.beta + arc.half_turn);
  e.sin_chord = std::sin(e.beta + arc.half_turn);
  e.cos_turn = std::cos(2.0 * arc.half_turn);
  e.sin_turn = std::sin(2.0 * arc.half_turn);
}

std::pair<double, double> LaneEnv::Transition(int action) {
  RA_CHECK(action >= 0 && action < kNumActions);
  RA_CHECK_MSG(!done(), "Step called on a finished episode");
  return TransitionOf(state_, action);
}

[[gnu::always_inline]] inline std::pair<double, double> LaneEnv::TransitionOf(EnvState& s, int action) {
  const double ddelta = kActionSign[static_cast<std::size_t>(action)] * config_.steer_step;
  const double delta = std::clamp(s.delta + ddelta, -config_.delta_max, config_.delta_max);
  // A state's β is the cache entry's for its δ (every state's β was computed from its δ,
  // and δ is never −0), so writing them unconditionally changes nothing where δ held, and
  // spares a branch that random actions mispredict a third of the time.
  const SlipEntry& slip = Slip(delta);
  s.delta = delta;
  s.beta = slip.beta;
  s.sin_beta = slip.sin_beta;
  s.cos_beta = slip.cos_beta;
  // The exact-arc step of bicycle.h (BicycleStepAlongArc), with the chord's direction
  // θ + β + ω·dt/2 and the new heading θ + ω·dt turned by angle addition from the carried
  // cos θ, sin θ: one rounding per step instead of libm's sincos (the heading's drift is
  // ~1e-15 rad over an episode; tests/sim compare against the closed form).
  const double c = s.cos_theta, sn = s.sin_theta;
  s.x += slip.chord * (c * slip.cos_chord - sn * slip.sin_chord);
  s.y += slip.chord * (sn * slip.cos_chord + c * slip.sin_chord);
  s.theta += 2.0 * slip.half_turn;
  s.cos_theta = c * slip.cos_turn - sn * slip.sin_turn;
  s.sin_theta = sn * slip.cos_turn + c * slip.sin_turn;
  const Projection proj = track_->ProjectInline(s.x, s.y, s.proj_index);
  const double progress = proj.s - s.s;
  s.s = proj.s;
  s.d = proj.d;
  s.psi = WrapAngle(s.theta - proj.theta);
  s.kappa = proj.kappa;
  s.proj_index = proj.index;
  s.t += 1;
  s.terminated = std::abs(s.d) > config_.lane_half_width;
  s.truncated = !s.terminated && (s.t >= config_.max_steps || s.s >= end_s_);
  return {ddelta, progress};
}

void LaneEnv::FillLookahead(double* out) const {
  // Angles in the vehicle frame need no wrapping: atan2 already lands in (-π, π]. The
  // points are gathered first so the eight atan2s run as one vectorised loop.
  const double c = state_.cos_theta, sn = state_.sin_theta;
  double fwd[8], left[8];
  for (int k = 0; k < 8; ++k) {
    const TrackPoint p = track_->At(state_.s + (k + 1) * config_.lookahead);
    const double dx = p.x - state_.x, dy = p.y - state_.y;
    fwd[k] = dx * c + dy * sn;
    left[k] = dy * c - dx * sn;
  }
  for (int k = 0; k < 8; ++k) out[k] = FastAtan2(left[k], fwd[k]);
}

Observation LaneEnv::Observe() const {
  Observation obs;
  obs[0] = std::abs(state_.d);
  obs[1] = state_.psi;
  FillLookahead(obs.data() + 2);
  return obs;
}

reward::StepVars LaneEnv::CurrentVars(double ddelta, double progress) const {
  reward::StepVars v;
  WriteVars(v, ddelta, progress);
  return v;
}

void LaneEnv::WriteVars(reward::StepVars& v, double ddelta, double progress) const {
  WriteVarsOf(state_, v, ddelta, progress);
}

inline void LaneEnv::WriteVarsOf(const EnvState& st, reward::StepVars& v, double ddelta,
                                 double progress) const {
  v[Var::kD] = st.d;
  v[Var::kPsi] = st.psi;
  v[Var::kV] = config_.speed;
  v[Var::kVx] = config_.speed * st.cos_beta;
  v[Var::kVy] = config_.speed * st.sin_beta;
  v[Var::kDelta] = st.delta;
  v[Var::kDdelta] = ddelta;
  v[Var::kKappa] = st.kappa;
  v[Var::kProgress] = progress;
  v[Var::kT] = st.t;
  v[Var::kW] = config_.lane_half_width;
  v[Var::kOffTrack] = st.terminated ? 1.0 : 0.0;
  v[Var::kTruncated] = st.truncated ? 1.0 : 0.0;
}

StepOutcome LaneEnv::Advance(int action) {
  const auto [ddelta, progress] = Transition(action);
  StepOutcome out{0.0, state_.terminated, state_.truncated};
  if (reward_) {
    reward::StepVars v = CurrentVars(ddelta, progress);
    if (needed_ & reward::kLookMask) FillLookahead(&v[Var::kLook1]);
    out.reward = reward_->Evaluate(v);
  }
  return out;
}

StepOutcome LaneEnv::Transit(int action, reward::StepVars* vars) {
  const auto [ddelta, progress] = Transition(action);
  if (vars != nullptr) {
    // Written in place: building the record on the stack and copying it stalled on store
    // forwarding (wide loads over narrow stores), a fifth of a planner step (perf).
    WriteVars(*vars, ddelta, progress);
    if (needed_ & reward::kLookMask) FillLookahead(&(*vars)[Var::kLook1]);
  }
  return {0.0, state_.terminated, state_.truncated};
}

int LaneEnv::TransitRandom(Rng& rng, int steps, reward::StepVars* __restrict vars, int* __restrict actions) {
  int h = 0;
  if (needed_ & reward::kLookMask) {
    for (; h < steps && !done(); ++h) {
      actions[h] = static_cast<int>(rng.Below(kNumActions));
      Transit(actions[h], &vars[h]);
    }
    return h;
  }
  // A local copy: the reward inputs are doubles too, and writing them through a pointer
  // would make the compiler reload the member state after every store.
  // The generator too: through the reference its state went back to memory every step.
  EnvState s = state_;
  Rng r = rng;
  for (; h < steps && !s.terminated && !s.truncated; ++h) {
    const int action = static_cast<int>(r.Below(kNumActions));
    actions[h] = action;
    const auto [ddelta, progress] = TransitionOf(s, action);
    WriteVarsOf(s, vars[h], ddelta, progress);
  }
  state_ = s;
  rng = r;
  return h;
}

StepResult LaneEnv::Step(int action) {
  const auto [ddelta, progress] = Transition(action);
  // The lookahead angles are computed once, into the reward's inputs, and copied to the
  // observation (Observe() would build a second array to copy from).
  StepResult r;
  r.vars = CurrentVars(ddelta, progress);
  double* look = &r.vars[Var::kLook1];
  FillLookahead(look);
  r.obs[0] = std::abs(state_.d);
  r.obs[1] = state_.psi;
  std::copy(look, look + 8, r.obs.begin() + 2);
  r.reward = reward_ ? reward_->Evaluate(r.vars) : 0.0;
  r.terminated = state_.terminated;
  r.truncated = state_.truncated;
  return r;
}

}  // namespace ra::sim
