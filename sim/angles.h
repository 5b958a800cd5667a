#pragma once

#include <cmath>
#include <numbers>

namespace ra::sim {

// Wraps an angle to (-π, π].
inline double WrapAngle(double a) {
  constexpr double kPi = std::numbers::pi;
  if (a > -kPi && a <= kPi) return a;  // the common case costs one compare pair
  a = std::remainder(a, 2 * kPi);
  if (a <= -kPi) a += 2 * kPi;
  return a;
}

}  // namespace ra::sim
