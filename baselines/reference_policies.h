// Reference policies: the sanity floor (`hold`: never steer) and ceiling (pure pursuit)
// of every ranking, plus a uniformly random policy for learning baselines.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "common/error.h"
#include "common/rng.h"
#include "sim/evaluation.h"
#include "sim/policy.h"

namespace ra::baselines {

class HoldPolicy : public sim::Policy {
 public:
  int Act(const sim::LaneEnv&) override { return sim::kHoldAction; }
};

class RandomPolicy : public sim::Policy {
 public:
  explicit RandomPolicy(std::uint64_t seed) : seed_(seed), rng_(seed) {}
  // Each episode draws from a stream of (seed, track seed): episodes are independent of
  // the order they run in.
  void BeginEpisode(const sim::LaneEnv& env) override;
  int Act(const sim::LaneEnv&) override { return static_cast<int>(rng_.Below(sim::kNumActions)); }

 private:
  std::uint64_t seed_;
  Rng rng_;
};

// Geometric pure pursuit on the bicycle (the law is sim/pure_pursuit.h): the action is
// the discrete increment whose resulting steering is nearest the wanted δ* (hold on ties).
class PurePursuitPolicy : public sim::Policy {
 public:
  // lookahead <= 0 means "max(6 m, 0.8 s × speed)".
  explicit PurePursuitPolicy(double lookahead = 0.0) : lookahead_(lookahead) {}
  int Act(const sim::LaneEnv& env) override;
  // The continuous steering the controller wants in the current state, rad.
  double WantedSteering(const sim::LaneEnv& env) const;

 private:
  double lookahead_;
};

// "hold", "pure-pursuit", "random" (random uses `seed`).
Result<std::unique_ptr<sim::Policy>> MakeReferencePolicy(const std::string& name,
                                                          std::uint64_t seed = 0);

// The reference rows of every ranking: hold (floor) and pure pursuit (ceiling).
std::vector<sim::NamedPolicy> StandardReferences();

}  // namespace ra::baselines
