// atan2 in plain arithmetic, for the observation's eight lookahead angles per step: the
// C library's atan2 alone would cost more than the 200 ns/step budget (docs/environment.md: ≥ 5 M
// steps/s). Range reduction to |t| ≤ tan(π/8), then atan(t) = t·P(t²) with P a degree-9
// Chebyshev fit of atan(√z)/√z on [0, tan²(π/8)] (coefficients computed for this project;
// max error 7e-16 rad on the reduced range, ~1e-15 after reconstruction, checked against
// std::atan2 by a test). Being our own code, it also gives the same bits on every libm.
#pragma once

#include <cmath>
#include <numbers>

namespace ra::sim {

inline double FastAtan2(double y, double x) {
  constexpr double kPi = std::numbers::pi;
  constexpr double kTanPi8 = 0.41421356237309503;  // √2 − 1
  constexpr double kCenter = 0.085786437626905;    // tan²(π/8) / 2: P's expansion point
  const double ax = std::abs(x), ay = std::abs(y);
  const bool swapped = ay > ax;
  // Branch-free (selects only) so loops over several angles vectorise; (0, 0) gives 0.
  const double hi = swapped ? ay : (ax == 0 ? 1.0 : ax);
  const double lo = swapped ? ax : ay;
  // t = lo/hi ∈ [0, 1]; above tan(π/8) use atan(t) = π/4 + atan((t−1)/(t+1)).
  // The operands are selected before the one division: a vectorised loop then divides
  // once per lane instead of computing both quotients and blending (same bits).
  const bool upper = lo > kTanPi8 * hi;
  const double t = (upper ? lo - hi : lo) / (upper ? lo + hi : hi);
  const double u = (t * t - kCenter) / kCenter;
  double p = -6.4712679659351124e-12;
  p = p * u + 9.004663681366765e-11;
  p = p * u + -1.2745509092582097e-09;
  p = p * u + 1.8604806917288386e-08;
  p = p * u + -2.780683979741738e-07;
  p = p * u + 4.2965500827440994e-06;
  p = p * u + -6.980070650250414e-05;
  p = p * u + 0.00123359187896728;
  p = p * u + -0.025900195459817206;
  p = p * u + 0.972791817360355;
  double r = (upper ? kPi / 4 : 0.0) + t * p;
  if (swapped) r = kPi / 2 - r;
  if (x < 0) r = kPi - r;
  return y < 0 ? -r : r;
}

}  // namespace ra::sim
