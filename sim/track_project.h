// Track::ProjectInline and its helpers: the foot-point search of sim/track.h, inline for
// the simulator's step (docs/environment.md, "Speed"). Include it only from translation
// units compiled with the simulator's flags (sim/CMakeLists.txt): the out-of-line
// Track::Project is this code compiled there, and other flags could round differently.
#pragma once

#include <algorithm>
#include <cmath>
#include <type_traits>

#include "sim/track.h"

namespace ra::sim {

inline double Track::ParamOn(int i, double x, double y) const {
  const Segment& g = segments_[static_cast<std::size_t>(i)];
  return ((x - g.ax) * g.ex + (y - g.ay) * g.ey) * g.inv_len2;
}

inline Track::Foot Track::FootOn(int i, double x, double y) const {
  const Segment& g = segments_[static_cast<std::size_t>(i)];
  const double px = x - g.ax, py = y - g.ay;
  const double side = g.ex * py - g.ey * px;  // > 0 when the query is left of the segment
  const double u = (px * g.ex + py * g.ey) * g.inv_len2;
  if (u >= 0 && u <= 1) {
    // A foot inside the segment: the distance is the cross product over the length, so
    // the usual step needs no square root.
    const double d = side * g.inv_len;
    return {u, d * d, d};
  }
  const double t = std::clamp(u, 0.0, 1.0);
  const double fx = px - t * g.ex, fy = py - t * g.ey;  // from foot point to query
  const double dist2 = fx * fx + fy * fy;
  const double dist = std::sqrt(dist2);
  return {t, dist2, side >= 0 ? dist : -dist};
}

inline Projection Track::FromFoot(int i, const Foot& f) const {
  const TrackPoint& a = points_[static_cast<std::size_t>(i)];
  const TrackPoint& b = points_[static_cast<std::size_t>(i + 1)];
  const double t = f.t;
  return {i, (i + t) * spacing_, f.d, a.theta + t * (b.theta - a.theta), a.kappa + t * (b.kappa - a.kappa)};
}

inline Projection Track::OnSegment(int i, double x, double y) const { return FromFoot(i, FootOn(i, x, y)); }

[[gnu::always_inline]] inline Projection Track::ProjectInline(double x, double y, int hint) const {
  const int last = size() - 2;
  int i = std::clamp(hint, 0, last);
  const int start = i;
  auto param = [&](int k) { return ParamOn(k, x, y); };
  const double t = param(i);
  if (t > 1) {
    // Walk forward until the foot lies on the segment, or on the vertex between two
    // segments (the query is then on the outside of a bend: t > 1 here, < 0 next).
    while (i < last) {
      const double next = param(i + 1);
      if (next < 0) break;
      ++i;
      if (next <= 1) break;
    }
  } else if (t < 0) {
    while (i > 0) {
      const double prev = param(i - 1);
      if (prev > 1) break;
      --i;
      if (prev >= 0) break;
    }
  }
  // On the inside of a bend the query can project onto two neighbouring segments; keep
  // the nearer foot point, as the global search would. A neighbour is rejected on its
  // squared distance (dist² ≥ best² implies |d| ≥ |best.d|), which FootOn gives without
  // a square root unless the foot is a vertex; otherwise |d| decides. A neighbour whose
  // foot clamps to the vertex it shares with the best segment is no nearer (that vertex
  // lies on the best segment) and is rejected on its parameter alone: the usual case on a
  // straight or the outside of a bend, where the clamped foot's square root and the
  // interpolation were most of the projection (perf, docs/environment.md "Speed").
  // The search keeps the best foot and interpolates its fields once, at the end; each
  // direction is its own loop, so the compiler sees a constant step.
  int best_index = i;
  Foot best = FootOn(i, x, y);
  auto refine = [&](auto step_constant) {
    constexpr int step = decltype(step_constant)::value;
    for (int k = best_index + step; k >= 0 && k <= last; k += step) {
      const double u = ParamOn(k, x, y);
      if (step > 0 ? u <= 0 : u >= 1) break;
      const Foot f = FootOn(k, x, y);
      if (f.dist2 >= best.dist2) break;
      if (std::abs(f.d) >= std::abs(best.d)) break;
      best = f;
      best_index = k;
    }
  };
  // A walk that moved forward saw P(i − 1) > 1 (it steps on only past a segment's end),
  // one that moved back saw P(i + 1) < 0: that neighbour is rejected already.
  if (i <= start) refine(std::integral_constant<int, -1>{});
  if (i >= start) refine(std::integral_constant<int, +1>{});
  return FromFoot(best_index, best);
}

}  // namespace ra::sim
