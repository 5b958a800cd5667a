#include "sim/track.h"

#include <algorithm>
#include <cmath>

#include "common/check.h"
#include "common/rng.h"
#include "sim/track_project.h"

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

Projection Track::Project(double x, double y, int hint) const { return ProjectInline(x, y, hint); }

Projection Track::ProjectBruteForce(double x, double y) const {
  Projection best = OnSegment(0, x, y);
  for (int i = 1; i <= size() - 2; ++i) {
    const Projection p = OnSegment(i, x, y);
    if (std::abs(p.d) < std::abs(best.d)) best = p;
  }
  return best;
}

}  // namespace ra::sim
