#include "plots/track_map.h"

#include <algorithm>
#include <cmath>

namespace ra::plots {
namespace {

// Centerline samples every ~1 m between [0, s_end] (enough for a smooth edge at 800 px).
std::vector<sim::TrackPoint> Samples(const sim::Track& track, double s_end) {
  std::vector<sim::TrackPoint> out;
  const double end = std::clamp(s_end, 0.0, track.length());
  const int n = std::max(2, static_cast<int>(std::ceil(end / 1.0)) + 1);
  for (int i = 0; i < n; ++i) out.push_back(track.At(end * i / (n - 1)));
  return out;
}

PathPoint Offset(const sim::TrackPoint& p, double d) {
  return {p.x - d * std::sin(p.theta), p.y + d * std::cos(p.theta)};
}

}  // namespace

double ReachedArcLength(const sim::Track& track, const std::vector<PathPoint>& points) {
  double s = 0;
  int hint = 0;
  for (const PathPoint& p : points) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y)) continue;
    const sim::Projection pr = track.Project(p.x, p.y, hint);
    hint = pr.index;
    s = std::max(s, pr.s);
  }
  return s;
}

void AddTrackExtent(const sim::Track& track, double w, double s_end, Extent& x, Extent& y) {
  for (const sim::TrackPoint& p : Samples(track, s_end)) {
    for (double d : {-w, w}) {
      const PathPoint e = Offset(p, d);
      x.Add(e.x);
      y.Add(e.y);
    }
  }
}

void DrawTrack(SvgWriter& svg, const Axes& a, const sim::Track& track, double w, double s_end) {
  const std::vector<sim::TrackPoint> samples = Samples(track, s_end);
  PathData lane, left, right, center;
  for (const auto& p : samples) {
    const PathPoint l = Offset(p, w);
    lane.Point(a.x(l.x), a.y(l.y));
    left.Point(a.x(l.x), a.y(l.y));
    const PathPoint r = Offset(p, -w);
    right.Point(a.x(r.x), a.y(r.y));
    center.Point(a.x(p.x), a.y(p.y));
  }
  for (auto it = samples.rbegin(); it != samples.rend(); ++it) {
    const PathPoint r = Offset(*it, -w);
    lane.Point(a.x(r.x), a.y(r.y));
  }
  lane.Close();
  svg.Open("g", {{"class", "track"}});
  svg.Empty("path", {{"d", lane.str()}, {"fill", "#eeeeee"}, {"stroke", "none"}});
  for (const PathData* edge : {&left, &right}) {
    svg.Empty("path", {{"class", "lane-edge"}, {"d", edge->str()}, {"fill", "none"}, {"stroke", "#555555"},
                       {"stroke-width", "1.5"}});
  }
  svg.Empty("path", {{"class", "centerline"}, {"d", center.str()}, {"fill", "none"}, {"stroke", "#aaaaaa"},
                     {"stroke-dasharray", "6 6"}});
  svg.Close();
}

std::vector<double> LateralOffsets(const sim::Track& track, const std::vector<PathPoint>& points) {
  std::vector<double> out;
  out.reserve(points.size());
  int hint = 0;
  for (const PathPoint& p : points) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y)) {
      out.push_back(0);
      continue;
    }
    const sim::Projection pr = track.Project(p.x, p.y, hint);
    hint = pr.index;
    out.push_back(std::abs(pr.d));
  }
  return out;
}

}  // namespace ra::plots
