// Code generation: CheckedSpec -> Program. Lets are computed once (value numbering
// shares them and any repeated subexpression), parameters and constant subexpressions
// are folded, dead code is dropped, and temporaries get reused registers.
#pragma once

#include <array>
#include <optional>

#include "common/error.h"
#include "reward/checker.h"
#include "reward/program.h"
#include "reward/step_vars.h"

namespace ra::reward {

struct LowerOptions {
  // Replace abs/min/max/clamp/sign by their smoothed forms (evaluator.h, Smooth<S>).
  bool smooth = false;
  double smooth_eps = 1e-3;  // epsilon of the smoothed forms, in the argument's units
  // Variables given a fixed value (e.g. off_track = 0 for the in-lane program); their
  // uses are folded, so a `?:` on them disappears.
  std::array<std::optional<double>, kNumVars> fixed{};
};

Result<Program> Lower(const CheckedSpec& spec, const LowerOptions& options);

}  // namespace ra::reward
