#include "sim/track.h"

#include <cmath>
#include <cstring>
#include <numbers>

#include <gtest/gtest.h>

#include "common/rng.h"

namespace ra::sim {
namespace {

TEST(Track, SameSeedIsBitIdenticalDifferentSeedsDiffer) {
  const EnvConfig c;
  const Track a = Track::Generate(7, c), b = Track::Generate(7, c), other = Track::Generate(8, c);
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(std::memcmp(a.points().data(), b.points().data(), a.size() * sizeof(TrackPoint)), 0);
  EXPECT_EQ(a.start().offset, b.start().offset);
  EXPECT_EQ(a.start().heading, b.start().heading);
  EXPECT_NE(a.point(a.size() - 1).y, other.point(other.size() - 1).y);
  EXPECT_NE(a.start().offset, other.start().offset);
}

TEST(Track, CurvatureBoundedHeadingBelowRightAngleAndLongEnough) {
  const EnvConfig c;
  for (std::uint64_t seed = 0; seed < 300; ++seed) {
    const Track t = Track::Generate(seed, c);
    EXPECT_GE(t.length(), c.speed * c.dt * c.max_steps + 8 * c.lookahead);
    double max_dk = 0;
    for (int i = 0; i < t.size(); ++i) {
      ASSERT_LE(std::abs(t.point(i).kappa), c.kappa_max + 1e-12) << seed;
      ASSERT_LT(std::abs(t.point(i).theta), std::numbers::pi / 2) << "seed " << seed;
      if (i > 0) max_dk = std::max(max_dk, std::abs(t.point(i).kappa - t.point(i - 1).kappa));
    }
    // Linear ramps: curvature changes by at most kappa_max/ramp per metre (no jumps).
    EXPECT_LE(max_dk, c.kappa_max / c.ramp * c.sample_spacing + 1e-12);
    EXPECT_LE(std::abs(t.start().offset), c.start_offset_max);
    EXPECT_LE(std::abs(t.start().heading), c.start_heading_max);
  }
}

TEST(Track, SamplesAreSpacedByTheirArcLength) {
  const Track t = Track::Generate(3, EnvConfig{});
  for (int i = 1; i < t.size(); ++i) {
    const double chord = std::hypot(t.point(i).x - t.point(i - 1).x, t.point(i).y - t.point(i - 1).y);
    ASSERT_NEAR(chord, 0.5, 1e-4);
  }
}

TEST(Track, LocalProjectionEqualsBruteForce) {
  const EnvConfig c;
  Rng rng(99);
  for (std::uint64_t seed = 0; seed < 5; ++seed) {
    const Track t = Track::Generate(seed, c);
    int hint = 0;
    // Walk along the track with random lateral offsets inside twice the lane, the way a
    // car's projections arrive (each near the previous one).
    for (double s = 0; s < t.length() - 1; s += rng.Uniform(0.2, 3.0)) {
      const TrackPoint p = t.At(s);
      const double off = rng.Uniform(-3.0, 3.0);
      const double x = p.x - std::sin(p.theta) * off, y = p.y + std::cos(p.theta) * off;
      const Projection local = t.Project(x, y, hint);
      const Projection brute = t.ProjectBruteForce(x, y);
      ASSERT_NEAR(local.s, brute.s, 1e-9) << "seed " << seed << " s " << s;
      ASSERT_NEAR(local.d, brute.d, 1e-9);
      ASSERT_NEAR(std::abs(local.d), std::abs(off), 2e-3);  // polyline vs. arc
      hint = local.index;
    }
  }
}

TEST(Track, AtInterpolatesBetweenSamples) {
  const Track t = Track::Generate(11, EnvConfig{});
  const TrackPoint a = t.point(10), b = t.point(11);
  const TrackPoint m = t.At(10.5 * t.spacing());
  EXPECT_NEAR(m.x, 0.5 * (a.x + b.x), 1e-12);
  EXPECT_NEAR(m.y, 0.5 * (a.y + b.y), 1e-12);
  EXPECT_NEAR(m.theta, 0.5 * (a.theta + b.theta), 1e-12);
}

}  // namespace
}  // namespace ra::sim
