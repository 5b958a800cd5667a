// Track::Project (the windowed search) against ProjectWalk (one segment at a time) and the
// brute-force scan: bit for bit on seeded tracks and on hand-made hard ones (hairpins, a
// track that comes back close to itself, vertices sharper than any generated bend), with
// hints near the answer, far behind it and far ahead of it (the window's fallback).
#include <bit>
#include <cmath>
#include <cstdint>
#include <functional>
#include <numbers>
#include <vector>

#include <gtest/gtest.h>

#include "common/rng.h"
#include "sim/track.h"

namespace ra::sim {
namespace {

constexpr double kSpacing = 0.5;

// A centerline integrated from a curvature profile κ(s), the way Track::Generate does.
Track FromCurvature(double length, const std::function<double(double)>& kappa) {
  std::vector<TrackPoint> pts = {{0.0, 0.0, 0.0, kappa(0.0)}};
  for (double s = kSpacing; s <= length; s += kSpacing) {
    const TrackPoint& p = pts.back();
    const double k = kappa(s);
    const double theta = p.theta + 0.5 * (p.kappa + k) * kSpacing;
    const double mid = 0.5 * (p.theta + theta);
    pts.push_back({p.x + kSpacing * std::cos(mid), p.y + kSpacing * std::sin(mid), theta, k});
  }
  return Track::FromPoints(std::move(pts), kSpacing, StartState{});
}

// 20 m out, a half circle of radius r, 20 m back: the legs are 2r apart.
Track Hairpin(double r) {
  const double turn_end = 20.0 + std::numbers::pi * r;
  return FromCurvature(turn_end + 20.0, [=](double s) { return s > 20.0 && s <= turn_end ? 1.0 / r : 0.0; });
}

// Circles of radius 3 m for 1.8 turns: the last part runs beside the first.
Track Loop() {
  return FromCurvature(2 * std::numbers::pi * 3.0 * 1.8, [](double) { return 1.0 / 3.0; });
}

// A zigzag whose vertices turn by ±0.6 rad: every query near a vertex is on the outside
// or the inside of a sharp bend.
Track Zigzag() {
  std::vector<TrackPoint> pts;
  double x = 0, y = 0, theta = 0.3;
  for (int i = 0; i < 200; ++i) {
    pts.push_back({x, y, theta, 0.0});
    theta = (i / 3) % 2 == 0 ? 0.3 : -0.3;
    x += kSpacing * std::cos(theta);
    y += kSpacing * std::sin(theta);
  }
  return Track::FromPoints(std::move(pts), kSpacing, StartState{});
}

std::uint64_t Bits(double v) { return std::bit_cast<std::uint64_t>(v); }

void ExpectSameBits(const Projection& a, const Projection& b, const char* where) {
  ASSERT_EQ(a.index, b.index) << where;
  ASSERT_EQ(Bits(a.s), Bits(b.s)) << where;
  ASSERT_EQ(Bits(a.d), Bits(b.d)) << where;
  ASSERT_EQ(Bits(a.theta), Bits(b.theta)) << where;
  ASSERT_EQ(Bits(a.kappa), Bits(b.kappa)) << where;
}

// Queries along the track, each within `offset` of the centerline, arriving the way a
// car's do (`step_min`…`step_max` metres apart) with the previous answer as the hint;
// every few queries a hint far from the answer. Returns how many queries were checked.
int CheckAlong(const Track& t, double offset, double step_min, double step_max, std::uint64_t seed) {
  Rng rng(seed);
  int hint = 0, checked = 0;
  for (double s = 0; s < t.length() - 0.1; s += rng.Uniform(step_min, step_max)) {
    const TrackPoint p = t.At(s);
    const double off = rng.Uniform(-offset, offset);
    const double x = p.x - std::sin(p.theta) * off, y = p.y + std::cos(p.theta) * off;
    const Projection fast = t.Project(x, y, hint);
    ExpectSameBits(fast, t.ProjectWalk(x, y, hint), "near hint");
    // Hints far behind (a forward walk beyond the window), far ahead (a backward walk
    // beyond it), and anywhere.
    for (int far : {hint - 9, hint - 30, hint + 4, hint + 25, static_cast<int>(rng.Below(static_cast<std::uint32_t>(t.size())))}) {
      ExpectSameBits(t.Project(x, y, far), t.ProjectWalk(x, y, far), "far hint");
    }
    hint = fast.index;
    ++checked;
  }
  return checked;
}

TEST(Projection, WindowEqualsWalkBitForBitOnSeededTracks) {
  const EnvConfig c;
  for (std::uint64_t seed = 0; seed < 6; ++seed) {
    const Track t = Track::Generate(seed, c);
    // Car-like steps at 10 m/s (1 m) and at 50 m/s (5 m), inside twice the lane.
    EXPECT_GT(CheckAlong(t, 3.0, 0.2, 1.5, seed), 100);
    EXPECT_GT(CheckAlong(t, 3.0, 3.0, 6.0, seed + 100), 100);
  }
}

TEST(Projection, WindowEqualsWalkOnHairpinsLoopsAndSharpVertices) {
  for (const Track& t : {Hairpin(2.0), Hairpin(0.8), Loop(), Zigzag()}) {
    EXPECT_GT(CheckAlong(t, 1.5, 0.1, 1.2, 7), 20);
    EXPECT_GT(CheckAlong(t, 0.3, 0.05, 0.4, 8), 50);  // many queries next to the vertices
  }
}

TEST(Projection, EqualsBruteForceWhereTheNearestPointIsUnique) {
  // Within the lane of a hairpin whose legs are 4 m apart, the nearest centerline point is
  // on the car's own leg: the local search must find exactly the global one.
  const Track t = Hairpin(2.0);
  Rng rng(5);
  int hint = 0;
  for (double s = 0; s < t.length() - 0.1; s += rng.Uniform(0.2, 1.5)) {
    const TrackPoint p = t.At(s);
    const double off = rng.Uniform(-1.5, 1.5);
    const double x = p.x - std::sin(p.theta) * off, y = p.y + std::cos(p.theta) * off;
    const Projection fast = t.Project(x, y, hint);
    const Projection brute = t.ProjectBruteForce(x, y);
    ASSERT_NEAR(fast.s, brute.s, 1e-9) << "s " << s;
    ASSERT_NEAR(fast.d, brute.d, 1e-9) << "s " << s;
    hint = fast.index;
  }
}

TEST(Projection, ShortTracksUseTheWalk) {
  // Fewer segments than the window: Project is the walk itself.
  const Track t = Track::FromPoints({{0, 0, 0, 0}, {0.5, 0, 0, 0}, {1.0, 0, 0, 0}}, kSpacing, StartState{});
  for (int hint : {-3, 0, 1, 5}) ExpectSameBits(t.Project(0.7, 0.2, hint), t.ProjectWalk(0.7, 0.2, hint), "short");
  EXPECT_EQ(t.Project(0.7, 0.2, 0).index, 1);
  EXPECT_DOUBLE_EQ(t.Project(0.7, 0.2, 0).d, 0.2);
}

}  // namespace
}  // namespace ra::sim
