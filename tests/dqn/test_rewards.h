// Small hand-written rewards so the DQN tests do not depend on the DSL compiler.
#pragma once

#include <cmath>
#include <limits>

#include "reward/reward_fn.h"

namespace ra::dqn::testing {

// Paper reward 1: max(cos ψ − |d|, 0).
class KeepLaneReward final : public reward::RewardFn {
 public:
  double Evaluate(const reward::StepVars& v) const override {
    return std::max(std::cos(v[reward::Var::kPsi]) - std::abs(v[reward::Var::kD]), 0.0);
  }
  reward::VarMask UsedVariables() const override {
    return reward::VarBit(reward::Var::kPsi) | reward::VarBit(reward::Var::kD);
  }
};

// Returns NaN from the 5th step on (a broken reward must not poison training silently).
class NanReward final : public reward::RewardFn {
 public:
  double Evaluate(const reward::StepVars& v) const override {
    return v[reward::Var::kT] >= 5 ? std::numeric_limits<double>::quiet_NaN() : 1.0;
  }
  reward::VarMask UsedVariables() const override { return reward::VarBit(reward::Var::kT); }
};

}  // namespace ra::dqn::testing
