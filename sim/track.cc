#include "sim/track.h"

#include <algorithm>
#include <cmath>

#include "common/check.h"
#include "common/rng.h"

namespace ra::sim {
namespace {

// Streams of the seed: the track shape and the start state are drawn independently, so
// changing one generator never moves the other.
constexpr std::uint64_t kShapeStream = 0;
constexpr std::uint64_t kStartStream = 1;

// The curvature profile κ(s) as a little state machine: ramp linearly to the target,
// hold it for the segment's length, draw the next segment.
class CurvatureProfile {
 public:
  CurvatureProfile(const EnvConfig& c, Rng& rng) : c_(c), rng_(rng) { DrawSegment(); }

  // Curvature for the next sample, given the current track heading.
  double Next(double heading, double ds) {
    // Heading guard: past the limit, a target that does not turn back is replaced.
    if (std::abs(heading) > c_.heading_limit && target_ * heading >= 0) {
      const double magnitude = std::max(std::abs(rng_.Uniform(-1, 1)), 0.5) * c_.kappa_max;
      target_ = heading > 0 ? -magnitude : magnitude;
      hold_left_ = rng_.Uniform(c_.segment_min, c_.segment_max);
    }
    const double rate = c_.kappa_max / c_.ramp * ds;  // curvature change per sample
    if (kappa_ != target_) {
      const double gap = target_ - kappa_;
      kappa_ = std::abs(gap) <= rate ? target_ : kappa_ + std::copysign(rate, gap);
    } else {
      hold_left_ -= ds;
      if (hold_left_ <= 0) DrawSegment();
    }
    return kappa_;
  }

 private:
  void DrawSegment() {
    hold_left_ = rng_.Uniform(c_.segment_min, c_.segment_max);
    const bool straight = rng_.Uniform() < c_.straight_prob;
    const double k = rng_.Uniform(-c_.kappa_max, c_.kappa_max);
    target_ = straight ? 0.0 : k;
  }

  const EnvConfig& c_;
  Rng& rng_;
  double kappa_ = 0.0;
  double target_ = 0.0;
  double hold_left_ = 0.0;
};

}  // namespace

Track Track::Generate(std::uint64_t seed, const EnvConfig& c) {
  const double ds = c.sample_spacing;
  const auto samples = static_cast<std::size_t>(c.TrackSamples());

  Rng shape(MixSeed(seed, kShapeStream));
  CurvatureProfile profile(c, shape);
  std::vector<TrackPoint> pts;
  pts.reserve(samples);
  pts.push_back({0.0, 0.0, 0.0, 0.0});
  while (pts.size() < samples) {
    const TrackPoint& p = pts.back();
    const double kappa = profile.Next(p.theta, ds);
    const double theta = p.theta + 0.5 * (p.kappa + kappa) * ds;
    const double mid = 0.5 * (p.theta + theta);
    pts.push_back({p.x + ds * std::cos(mid), p.y + ds * std::sin(mid), theta, kappa});
  }

  Rng start_rng(MixSeed(seed, kStartStream));
  StartState start;
  start.offset = start_rng.Uniform(-c.start_offset_max, c.start_offset_max);
  start.heading = start_rng.Uniform(-c.start_heading_max, c.start_heading_max);

  Track t = FromPoints(std::move(pts), ds, start);
  t.seed_ = seed;
  return t;
}

Track Track::FromPoints(std::vector<TrackPoint> points, double spacing, StartState start) {
  RA_CHECK_GE(points.size(), std::size_t{2});
  RA_CHECK_GT(spacing, 0);
  Track t;
  t.spacing_ = spacing;
  t.points_ = std::move(points);
  t.start_ = start;
  t.segments_.reserve(t.points_.size() - 1);
  for (std::size_t i = 0; i + 1 < t.points_.size(); ++i) {
    const TrackPoint& a = t.points_[i];
    const TrackPoint& b = t.points_[i + 1];
    const double ex = b.x - a.x, ey = b.y - a.y;
    t.segments_.push_back({a.x, a.y, ex, ey, 1.0 / (ex * ex + ey * ey), 1.0 / std::sqrt(ex * ex + ey * ey)});
  }
  return t;
}

double Track::ParamOn(int i, double x, double y) const {
  const Segment& g = segments_[static_cast<std::size_t>(i)];
  return ((x - g.ax) * g.ex + (y - g.ay) * g.ey) * g.inv_len2;
}

Track::Foot Track::FootOn(int i, double x, double y) const {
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

Projection Track::FromFoot(int i, const Foot& f) const {
  const TrackPoint& a = points_[static_cast<std::size_t>(i)];
  const TrackPoint& b = points_[static_cast<std::size_t>(i + 1)];
  const double t = f.t;
  return {i, (i + t) * spacing_, f.d, a.theta + t * (b.theta - a.theta), a.kappa + t * (b.kappa - a.kappa)};
}

Projection Track::OnSegment(int i, double x, double y) const { return FromFoot(i, FootOn(i, x, y)); }

Projection Track::Project(double x, double y, int hint) const {
  const int last = size() - 2;
  int i = std::clamp(hint, 0, last);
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
  // a square root unless the foot is a vertex; otherwise |d| decides.
  const Foot first = FootOn(i, x, y);
  Projection best = FromFoot(i, first);
  double best_dist2 = first.dist2;
  for (int step : {-1, +1}) {
    for (int k = best.index + step; k >= 0 && k <= last; k += step) {
      const Foot f = FootOn(k, x, y);
      if (f.dist2 >= best_dist2) break;
      const Projection p = FromFoot(k, f);
      if (std::abs(p.d) >= std::abs(best.d)) break;
      best = p;
      best_dist2 = f.dist2;
    }
  }
  return best;
}

Projection Track::ProjectBruteForce(double x, double y) const {
  Projection best = OnSegment(0, x, y);
  for (int i = 1; i <= size() - 2; ++i) {
    const Projection p = OnSegment(i, x, y);
    if (std::abs(p.d) < std::abs(best.d)) best = p;
  }
  return best;
}

}  // namespace ra::sim
