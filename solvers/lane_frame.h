// The lane constraint's geometry: the signed lateral offset d, the relative heading ψ and
// the arc-length offset of a point, measured against the osculating circle of one
// centerline sample (the node's "anchor", chosen from a projection of the initial guess).
//
// In the anchor's tangent frame, a point p has along-track coordinate a and left
// coordinate b:  a = t·(p − c),  b = n·(p − c).  The circle of curvature κ through the
// anchor has its centre at (0, 1/κ); with q = sqrt((1 − κb)² + (κa)²) the distance to
// the circle, written without the 1/κ singularity (smooth through κ = 0, a line), is
//
//     d = (1 − q)/κ = (2b − κ(a² + b²)) / (1 + q),
//
// the foot point's tangent turns by φ = atan2(κa, 1 − κb), so ψ = θ − θ_anchor − φ, and
// the foot point lies Δs = φ/κ = a/(1 − κb) · atan(t)/t (t = κa/(1 − κb)) along the track.
//
// Error: a clothoid centerline departs from its osculating circle by at most
// |κ'|·Δs³/6 at distance Δs from the anchor. With anchors re-chosen until every node lies
// within 1 m of its anchor (baselines/mpc.cc) and |κ'| ≤ κ_max/ramp = 1/600 m⁻² by
// default, the model's d is within 0.3 mm of the true offset (the simulator's polyline
// projection adds κh²/8 ≈ 1 mm for h = 0.5 m samples); the lane margin covers both.
#pragma once

#include <cmath>

#include "solvers/jet.h"

namespace ra::solvers {

struct Anchor {
  double x = 0, y = 0;   // centerline sample, m
  double theta = 0;      // tangent angle, rad
  double cos_t = 1, sin_t = 0;
  double kappa = 0;      // curvature, 1/m
  double s = 0;          // arc length of the sample, m
};

template <class S>
struct FramePoint {
  S d;     // signed lateral offset from the circle, m (left > 0)
  S phi;   // tangent turn from the anchor to the foot point, rad
  S ds;    // arc length from the anchor to the foot point, m
};

template <class S>
FramePoint<S> ToFrame(const Anchor& an, const S& x, const S& y) {
  using std::atan2;
  using std::sqrt;
  const S dx = x - an.x, dy = y - an.y;
  const S a = an.cos_t * dx + an.sin_t * dy;
  const S b = an.cos_t * dy - an.sin_t * dx;
  const S one_minus = 1.0 - an.kappa * b;
  const S ka = an.kappa * a;
  const S q = sqrt(one_minus * one_minus + ka * ka);
  FramePoint<S> out;
  out.d = (2.0 * b - an.kappa * (a * a + b * b)) / (1.0 + q);
  out.phi = atan2(ka, one_minus);
  const S t = ka / one_minus;
  out.ds = a / one_minus * AtanOverX(t);
  return out;
}

// d only (the lane constraint): cheaper, no atan.
template <class S>
S LateralOffset(const Anchor& an, const S& x, const S& y) {
  using std::sqrt;
  const S dx = x - an.x, dy = y - an.y;
  const S a = an.cos_t * dx + an.sin_t * dy;
  const S b = an.cos_t * dy - an.sin_t * dx;
  const S one_minus = 1.0 - an.kappa * b;
  const S ka = an.kappa * a;
  const S q = sqrt(one_minus * one_minus + ka * ka);
  return (2.0 * b - an.kappa * (a * a + b * b)) / (1.0 + q);
}

}  // namespace ra::solvers
