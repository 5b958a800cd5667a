// cos and sin as the DSL defines them (docs/dsl.md): a Taylor polynomial where |x| ≤ π/4,
// libm elsewhere. A reward's angles (ψ, δ, the lookahead angles) are almost always that
// small, and libm's cos of ψ was a tenth of a ranking episode's CPU (docs/mcts.md, "Where
// the time goes"); the polynomial has no branch, so the batch evaluator runs it as one
// vector loop over a rollout's steps. Every scalar type takes its value from here (double,
// Dual, the test's Eigen autodiff), so a reward gives the same bits in every evaluator.
#pragma once

#include <cmath>
#include <numbers>

namespace ra::reward {

inline constexpr double kTrigPolyLimit = std::numbers::pi / 4;

// Truncation after x¹⁶/16! (cos) and x¹⁷/17! (sin): the next term is below 2e-18 at π/4,
// so the error is Horner's rounding, within 2 ulp of the exact value (tests/reward).
inline double PolyCos(double x) {
  const double z = x * x;
  return 1.0 + z * (-1.0 / 2 + z * (1.0 / 24 + z * (-1.0 / 720 + z * (1.0 / 40320 + z * (-1.0 / 3628800 +
         z * (1.0 / 479001600 + z * (-1.0 / 87178291200.0 + z * (1.0 / 20922789888000.0))))))));
}

inline double PolySin(double x) {
  const double z = x * x;
  return x + x * z * (-1.0 / 6 + z * (1.0 / 120 + z * (-1.0 / 5040 + z * (1.0 / 362880 + z * (-1.0 / 39916800 +
         z * (1.0 / 6227020800.0 + z * (-1.0 / 1307674368000.0 + z * (1.0 / 355687428096000.0))))))));
}

inline double DslCos(double x) { return std::abs(x) <= kTrigPolyLimit ? PolyCos(x) : std::cos(x); }
inline double DslSin(double x) { return std::abs(x) <= kTrigPolyLimit ? PolySin(x) : std::sin(x); }

}  // namespace ra::reward
