// Track::Project (the walk from the previous segment) against the brute-force scan on
// seeded tracks and on hand-made hard ones: hairpins, a track that comes back onto itself,
// vertices sharper than any generated bend; with hints near the answer (a car's), far
// behind it and far ahead of it.
#include <cmath>
#include <cstdint>
#include <functional>
#include <initializer_list>
#include <utility>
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

// Circles of radius 3 m for 1.8 turns: the second lap runs over the first.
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

// A query `off` metres left of the centerline at arc length s.
std::pair<double, double> Beside(const Track& t, double s, double off) {
  const TrackPoint p = t.At(s);
  return {p.x - std::sin(p.theta) * off, p.y + std::cos(p.theta) * off};
}

// Queries along the track within `offset` of the centerline, `step_min`…`step_max` metres
// apart, each with the previous answer as its hint (as a car's arrive), plus hints `far`
// segments away: the distance found is the global one (ties between feet allowed).
int CheckAlong(const Track& t, double offset, double step_min, double step_max, std::uint64_t seed,
               std::initializer_list<int> far) {
  Rng rng(seed);
  int hint = 0, checked = 0;
  for (double s = 0; s < t.length() - 0.1; s += rng.Uniform(step_min, step_max)) {
    const auto [x, y] = Beside(t, s, rng.Uniform(-offset, offset));
    const double global = std::abs(t.ProjectBruteForce(x, y).d);
    const Projection local = t.Project(x, y, hint);
    EXPECT_NEAR(std::abs(local.d), global, 1e-12) << "s " << s << " hint " << hint;
    for (int f : far) EXPECT_NEAR(std::abs(t.Project(x, y, hint + f).d), global, 1e-12) << "s " << s << " far " << f;
    hint = local.index;
    ++checked;
  }
  return checked;
}

TEST(Projection, EqualsBruteForceOnSeededTracksFromNearAndFarHints) {
  const EnvConfig c;
  for (std::uint64_t seed = 0; seed < 6; ++seed) {
    const Track t = Track::Generate(seed, c);
    // Car-like steps at 10 m/s (1 m) and at 50 m/s (5 m), inside twice the lane.
    EXPECT_GT(CheckAlong(t, 3.0, 0.2, 1.5, seed, {-40, -9, 3, 25}), 100);
    EXPECT_GT(CheckAlong(t, 3.0, 3.0, 6.0, seed + 100, {-40, 25}), 100);
  }
}

TEST(Projection, EqualsBruteForceNextToSharpVertices) {
  // Queries on the inside and the outside of ±0.6 rad vertices, where two segments'
  // feet compete.
  EXPECT_GT(CheckAlong(Zigzag(), 0.3, 0.05, 0.4, 8, {-30, -6, 4, 20}), 150);
}

TEST(Projection, StaysOnTheCarsOwnLegOfAHairpin) {
  // Legs 4 m (and 1.6 m) apart: within the lane the nearest centerline point is on the
  // car's own leg, and the walk from the car's previous segment finds exactly it.
  EXPECT_GT(CheckAlong(Hairpin(2.0), 1.5, 0.1, 1.2, 7, {}), 50);
  EXPECT_GT(CheckAlong(Hairpin(0.8), 0.5, 0.1, 1.2, 9, {}), 50);
}

TEST(Projection, StaysOnTheCarsOwnLapOfATrackThatComesBackOntoItself) {
  // The second lap of the loop lies on the first: the global nearest point may be on
  // either lap, the local search keeps the car's (its segment moves by a few per step).
  const Track t = Loop();
  Rng rng(4);
  int hint = 0;
  for (double s = 0; s < t.length() - 0.1; s += rng.Uniform(0.2, 1.0)) {
    const double off = rng.Uniform(-1.0, 1.0);
    const auto [x, y] = Beside(t, s, off);
    const Projection p = t.Project(x, y, hint);
    ASSERT_NEAR(p.s, s, 0.1) << "s " << s;
    ASSERT_NEAR(p.d, off, 0.05) << "s " << s;
    hint = p.index;
  }
}

TEST(Projection, HintsOutsideTheTrackAreClamped) {
  const Track t = Track::FromPoints({{0, 0, 0, 0}, {0.5, 0, 0, 0}, {1.0, 0, 0, 0}}, kSpacing, StartState{});
  for (int hint : {-3, 0, 1, 5}) {
    EXPECT_EQ(t.Project(0.7, 0.2, hint).index, 1);
    EXPECT_DOUBLE_EQ(t.Project(0.7, 0.2, hint).d, 0.2);
  }
}

}  // namespace
}  // namespace ra::sim
