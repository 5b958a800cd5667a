// The one-method seam between a reward and whoever steps the simulator
// (OpenSpiel-style tiny interface): the compiled DSL implements it, and so can tests.
#pragma once

#include <string>

#include "reward/step_vars.h"

namespace ra::reward {

class RewardFn {
 public:
  virtual ~RewardFn() = default;
  virtual double Evaluate(const StepVars& vars) const = 0;
  // Which variables Evaluate reads; the simulator may skip computing the others.
  virtual VarMask UsedVariables() const = 0;
};

}  // namespace ra::reward
