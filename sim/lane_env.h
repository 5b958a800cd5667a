// The lane-keeping environment with a gym-like interface (docs/environment.md):
// Reset() -> obs, Step(action) -> {obs, reward, terminated, truncated, vars}, plus a
// plain-struct state that planners copy to branch (Clone / state() / Restore()).
#pragma once

#include <array>
#include <cstdint>
#include <memory>

#include "common/rng.h"
#include "reward/reward_fn.h"
#include "reward/step_vars.h"
#include "sim/env_config.h"
#include "sim/track.h"

namespace ra::sim {

inline constexpr int kNumActions = 3;
inline constexpr int kObsSize = 10;
// Action index order (docs/environment.md): 0 steers +steer_step, 1 holds, 2 steers -steer_step.
inline constexpr std::array<double, kNumActions> kActionSign = {+1.0, 0.0, -1.0};
inline constexpr int kHoldAction = 1;

// Paper Eq. 1: [|d|, ψ, ψ*₁ … ψ*₈].
using Observation = std::array<double, kObsSize>;

// Everything that changes during an episode; copying it is a full snapshot.
struct EnvState {
  double x = 0;          // centre of mass, m
  double y = 0;          // m
  double theta = 0;      // heading, rad (continuous)
  // cos θ and sin θ, carried from step to step by rotation (each step turns the heading
  // by an angle fixed by δ, so its sine and cosine are cached with δ's slip): a planner
  // step then needs no sincos (docs/environment.md, "Speed"). Whoever sets θ sets these.
  double cos_theta = 1;
  double sin_theta = 0;
  double delta = 0;      // steering angle, rad
  double s = 0;          // arc length of the projection, m
  double d = 0;          // signed lateral offset, m
  double psi = 0;        // heading relative to the tangent, rad, in (-π, π]
  double kappa = 0;      // curvature at the projection, 1/m
  double beta = 0;       // side slip for the current δ, rad (cached: δ changes rarely)
  double sin_beta = 0;   // sin β
  double cos_beta = 1;   // cos β
  int t = 0;             // steps taken
  int proj_index = 0;    // polyline segment of the projection (search hint)
  bool terminated = false;  // left the lane
  bool truncated = false;   // max_steps or the track's end
};

struct StepOutcome {
  double reward = 0;        // the reward function's value for this step (0 without one)
  bool terminated = false;  // |d| > w after the step
  bool truncated = false;   // max_steps reached or the track ended (never with terminated)
};

struct StepResult {
  Observation obs{};
  double reward = 0;
  bool terminated = false;
  bool truncated = false;
  reward::StepVars vars;  // the reward's inputs for this step ("info")
};

class LaneEnv {
 public:
  LaneEnv(std::shared_ptr<const Track> track, const EnvConfig& config,
          std::shared_ptr<const reward::RewardFn> reward = nullptr);

  // Generates the track for `seed` (SPEC: same seed, same track and start for everyone).
  static LaneEnv ForSeed(std::uint64_t seed, const EnvConfig& config,
                         std::shared_ptr<const reward::RewardFn> reward = nullptr);

  // Back to the track's seeded start.
  Observation Reset();
  // A new track for `seed`, then Reset().
  Observation Reset(std::uint64_t seed);

  StepResult Step(int action);
  // Planner's step: no observation, lookahead angles only if the reward reads them.
  StepOutcome Advance(int action);
  // The transition alone (outcome.reward stays 0): with `vars`, the reward's inputs for
  // the step are written there (lookahead angles only if the reward reads them), so a
  // caller can evaluate the reward later, over many steps at once (RewardFn::
  // EvaluateBatch). reward()->Evaluate(*vars) is exactly what Advance would return.
  StepOutcome Transit(int action, reward::StepVars* vars);
  // Up to `steps` Transits with uniformly random actions (one rng.Below(kNumActions) per
  // step, drawn only for steps taken), until the episode ends: the planner's random
  // rollout. Step h's inputs go to vars[h], its action to actions[h]; returns the steps
  // taken. The numbers of Transit in a loop, in one function that keeps the state in
  // registers (docs/environment.md, "Speed").
  int TransitRandom(Rng& rng, int steps, reward::StepVars* vars, int* actions);

  Observation Observe() const;
  // docs/dsl.md variables for the current state; `ddelta`/`progress` from the last step.
  reward::StepVars CurrentVars(double ddelta, double progress) const;
  // The same, written into `v` (the lookahead angles are left as they are).
  void WriteVars(reward::StepVars& v, double ddelta, double progress) const;

  const EnvState& state() const { return state_; }
  void Restore(const EnvState& state) { state_ = state; }
  LaneEnv Clone() const { return *this; }
  bool done() const { return state_.terminated || state_.truncated; }

  const Track& track() const { return *track_; }
  std::shared_ptr<const Track> shared_track() const { return track_; }
  const EnvConfig& config() const { return config_; }
  const reward::RewardFn* reward() const { return reward_.get(); }
  void set_reward(std::shared_ptr<const reward::RewardFn> reward);

 private:
  // Advances the state and returns (ddelta, progress) of the step.
  std::pair<double, double> Transition(int action);
  // The same on any state (TransitRandom's local copy), unchecked.
  std::pair<double, double> TransitionOf(EnvState& s, int action);
  void WriteVarsOf(const EnvState& state, reward::StepVars& v, double ddelta, double progress) const;
  void FillLookahead(double* out) const;

  // What a steering angle fixes for every step taken with it: β, sin β, cos β and the arc
  // (bicycle.h). δ only changes by ±steer_step, so an episode and its searches meet a few
  // dozen distinct angles; caching them saves a tan, an atan and three sin/cos on two of
  // three random-rollout steps (34 % of a ranking episode's CPU before, perf). Keyed by
  // the exact value, so the numbers are the ones computed without the cache.
  static constexpr std::uint64_t kEmptySlip = 0x7FF8DEADBEEF0000ULL;  // a NaN: no δ has it
  struct SlipEntry {
    std::uint64_t key = kEmptySlip;  // δ's bits (so +0 and −0 are distinct keys)
    double beta = 0, sin_beta = 0, cos_beta = 1, half_turn = 0, chord = 0;
    // The chord's direction relative to θ (β + ω·dt/2) and the step's turn (ω·dt).
    double cos_chord = 1, sin_chord = 0, cos_turn = 1, sin_turn = 0;
  };
  // 256 slots: a search meets a few dozen δ values (several bit patterns per multiple of
  // steer_step), and with 64 slots they collided often enough that 1.5 % of the lookups
  // of a 10 m/s ranking recomputed the slip (6 % of its CPU); with 256, 0.004 %.
  static constexpr int kSlipCacheBits = 8;
  static constexpr std::size_t kSlipCacheSize = std::size_t{1} << kSlipCacheBits;
  const SlipEntry& Slip(double delta);
  // A cache miss: out of line and cold, so the step's hit path keeps its registers.
  [[gnu::cold, gnu::noinline]] void FillSlip(SlipEntry& e, std::uint64_t bits, double delta) const;
  std::array<SlipEntry, kSlipCacheSize> slip_cache_{};

  std::shared_ptr<const Track> track_;
  EnvConfig config_;
  std::shared_ptr<const reward::RewardFn> reward_;
  reward::VarMask needed_ = 0;
  double end_s_ = 0;  // the episode truncates once the projection passes this, m
  EnvState state_;
};

}  // namespace ra::sim
