// A seeded lane-keeping track (docs/environment.md): a centerline made of constant-curvature
// segments of random length and curvature joined by linear curvature ramps (clothoids),
// sampled every `sample_spacing` metres.
//
// Shape guarantee: whenever the track heading passes ±heading_limit the generator ends
// the current segment and ramps to a curvature turning back, so |heading| stays below
// π/2 (checked by a test on many seeds). The centerline is then a graph over its
// initial direction and never crosses itself, so the nearest centerline point is unique
// within the lane and local projection equals global projection.
#pragma once

#include <algorithm>
#include <cstdint>
#include <memory>
#include <vector>

#include "sim/env_config.h"

namespace ra::sim {

struct TrackPoint {
  double x;      // m
  double y;      // m
  double theta;  // tangent angle, rad (continuous, not wrapped)
  double kappa;  // curvature, 1/m (left turn > 0)
};

struct Projection {
  int index;   // segment [index, index+1] of the sample polyline
  double s;    // arc length of the foot point, m
  double d;    // signed lateral offset, m (left of the tangent > 0)
  double theta;  // tangent angle at the foot point, rad
  double kappa;  // curvature at the foot point, 1/m
};

struct StartState {
  double offset;   // d₀, m
  double heading;  // ψ₀ relative to the tangent at s = 0, rad
};

class Track {
 public:
  // Deterministic: the same seed and generator fields give a bit-identical track on any
  // platform. The length covers max_steps at `speed` plus the lookahead, with margin.
  static Track Generate(std::uint64_t seed, const EnvConfig& config);

  // A track from explicit samples (tests build straight lines and circles this way).
  static Track FromPoints(std::vector<TrackPoint> points, double spacing, StartState start);

  std::uint64_t seed() const { return seed_; }
  double spacing() const { return spacing_; }
  double length() const { return spacing_ * static_cast<double>(points_.size() - 1); }
  int size() const { return static_cast<int>(points_.size()); }
  const TrackPoint& point(int i) const { return points_[static_cast<std::size_t>(i)]; }
  const std::vector<TrackPoint>& points() const { return points_; }
  StartState start() const { return start_; }

  // Interpolated centerline point at arc length s (clamped to the track), O(1). Inline so
  // the observation's eight lookahead points are computed as one vector loop.
  TrackPoint At(double s) const {
    const int last = size() - 2;
    const double u = std::clamp(s / spacing_, 0.0, static_cast<double>(last + 1));
    const int i = std::min(static_cast<int>(u), last);
    const double f = u - i;
    const TrackPoint& a = points_[static_cast<std::size_t>(i)];
    const TrackPoint& b = points_[static_cast<std::size_t>(i + 1)];
    return {a.x + f * (b.x - a.x), a.y + f * (b.y - a.y), a.theta + f * (b.theta - a.theta),
            a.kappa + f * (b.kappa - a.kappa)};
  }

  // Foot point of (x, y), searching from `hint` (the previous segment index) along the
  // polyline: O(1) amortised for a car that moves a few samples per step.
  Projection Project(double x, double y, int hint) const;
  // The same, inline (sim/track_project.h): for the simulator's step, where a call per
  // step kept the state in memory across it. Only the translation units built like
  // track.cc include it (sim/CMakeLists.txt), so both give the same bits.
  Projection ProjectInline(double x, double y, int hint) const;

  // Reference: scan of every segment (for tests).
  Projection ProjectBruteForce(double x, double y) const;

 private:
  // The foot point on segment i: its parameter, squared distance and side (the cheap
  // part of OnSegment; FromFoot adds the interpolated fields).
  struct Foot {
    double t;      // in [0, 1] along the segment
    double dist2;  // squared distance from the foot to the query, m²
    double d;      // signed distance, m (> 0 when the query is left of the segment)
  };
  Foot FootOn(int i, double x, double y) const;
  // The parameter of (x, y)'s foot on segment i's line (0 at its start, 1 at its end).
  double ParamOn(int i, double x, double y) const;
  Projection FromFoot(int i, const Foot& f) const;
  Projection OnSegment(int i, double x, double y) const;

  // What projecting onto segment [i, i+1] needs, precomputed: a planner step projects
  // about four times (the walk and both neighbours), and the division by the segment's
  // squared length was most of the projection's cost (docs/environment.md, "Speed").
  struct Segment {
    double ax, ay;    // start point, m
    double ex, ey;    // start to end, m
    double inv_len2;  // 1 / (ex² + ey²), 1/m²
    double inv_len;   // 1 / sqrt(ex² + ey²), 1/m
  };

  std::uint64_t seed_ = 0;
  double spacing_ = 0.5;
  std::vector<TrackPoint> points_;
  std::vector<Segment> segments_;
  StartState start_{};
};

}  // namespace ra::sim
