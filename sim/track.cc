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
  t.IndexSegments();
  return t;
}

void Track::IndexSegments() {
  const std::size_t n = points_.size() - 1;
  for (auto* v : {&seg_ax_, &seg_ay_, &seg_ex_, &seg_ey_, &seg_len2_}) v->resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const TrackPoint& a = points_[i];
    const TrackPoint& b = points_[i + 1];
    seg_ax_[i] = a.x;
    seg_ay_[i] = a.y;
    seg_ex_[i] = b.x - a.x;
    seg_ey_[i] = b.y - a.y;
    seg_len2_[i] = seg_ex_[i] * seg_ex_[i] + seg_ey_[i] * seg_ey_[i];
  }
}

Track::Foot Track::FootOn(int i, double x, double y) const {
  const auto k = static_cast<std::size_t>(i);
  const double ex = seg_ex_[k], ey = seg_ey_[k];
  const double px = x - seg_ax_[k], py = y - seg_ay_[k];
  const double t = std::clamp((px * ex + py * ey) / seg_len2_[k], 0.0, 1.0);
  const double fx = px - t * ex, fy = py - t * ey;  // from foot point to query
  const double side = ex * py - ey * px;  // > 0 when the query is left of the segment
  return {t, fx * fx + fy * fy, side};
}

Projection Track::FromFoot(int i, const Foot& f) const {
  const TrackPoint& a = points_[static_cast<std::size_t>(i)];
  const TrackPoint& b = points_[static_cast<std::size_t>(i + 1)];
  const double dist = std::sqrt(f.dist2);
  const double t = f.t;
  return {i, (i + t) * spacing_, f.side >= 0 ? dist : -dist, a.theta + t * (b.theta - a.theta),
          a.kappa + t * (b.kappa - a.kappa)};
}

Projection Track::OnSegment(int i, double x, double y) const { return FromFoot(i, FootOn(i, x, y)); }

Projection Track::Project(double x, double y, int hint) const {
  const int last = size() - 2;
  if (last + 1 < kProjectWindow) return ProjectWalk(x, y, hint);
  const int start = std::clamp(hint, 0, last);
  const int lo = std::clamp(start - kProjectBehind, 0, last + 1 - kProjectWindow);
  const int hi = lo + kProjectWindow - 1;
  // The same expressions as ProjectWalk's param and FootOn, for every window segment at
  // once: the walk's divisions no longer wait for each other.
  double param[kProjectWindow], t[kProjectWindow], dist2[kProjectWindow], side[kProjectWindow];
  for (int j = 0; j < kProjectWindow; ++j) {
    const auto k = static_cast<std::size_t>(lo + j);
    const double ex = seg_ex_[k], ey = seg_ey_[k];
    const double px = x - seg_ax_[k], py = y - seg_ay_[k];
    param[j] = (px * ex + py * ey) / seg_len2_[k];
    t[j] = std::clamp(param[j], 0.0, 1.0);
    const double fx = px - t[j] * ex, fy = py - t[j] * ey;
    dist2[j] = fx * fx + fy * fy;
    side[j] = ex * py - ey * px;
  }
  auto at = [&](int k) { return static_cast<std::size_t>(k - lo); };
  // ProjectWalk's walk and neighbour descent over the window's values; leaving the
  // window hands the query to ProjectWalk, which then finds the same answer alone.
  int i = start;
  if (param[at(i)] > 1) {
    while (i < last) {
      if (i + 1 > hi) return ProjectWalk(x, y, hint);
      const double next = param[at(i + 1)];
      if (next < 0) break;
      ++i;
      if (next <= 1) break;
    }
  } else if (param[at(i)] < 0) {
    while (i > 0) {
      if (i - 1 < lo) return ProjectWalk(x, y, hint);
      const double prev = param[at(i - 1)];
      if (prev > 1) break;
      --i;
      if (prev >= 0) break;
    }
  }
  Projection best = FromFoot(i, Foot{t[at(i)], dist2[at(i)], side[at(i)]});
  double best_dist2 = dist2[at(i)];
  for (int step : {-1, +1}) {
    for (int k = best.index + step; k >= 0 && k <= last; k += step) {
      if (k < lo || k > hi) return ProjectWalk(x, y, hint);
      if (dist2[at(k)] >= best_dist2) break;
      const Projection p = FromFoot(k, Foot{t[at(k)], dist2[at(k)], side[at(k)]});
      if (std::abs(p.d) >= std::abs(best.d)) break;
      best = p;
      best_dist2 = dist2[at(k)];
    }
  }
  return best;
}

Projection Track::ProjectWalk(double x, double y, int hint) const {
  const int last = size() - 2;
  int i = std::clamp(hint, 0, last);
  auto param = [&](int k) {
    const auto j = static_cast<std::size_t>(k);
    return ((x - seg_ax_[j]) * seg_ex_[j] + (y - seg_ay_[j]) * seg_ey_[j]) / seg_len2_[j];
  };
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
  // squared distance (sqrt is monotone, so dist² ≥ best² implies |d| ≥ |best.d|): the
  // usual case then costs no square root; otherwise |d| decides exactly as before.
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
