#include "plots/trajectories_svg.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "plots/axes.h"
#include "plots/json_access.h"
#include "plots/legend.h"
#include "plots/series_style.h"
#include "plots/svg_writer.h"

namespace ra::plots {
namespace {

constexpr double kWidth = 800, kHeight = 500;

// One path: the polyline, its end marker, and a cross on every point outside the lane.
void DrawPath(SvgWriter& svg, const Axes& a, const sim::Track& track, double w, const CandidatePath& path,
              const SeriesStyle& style, std::string_view kind) {
  svg.Open("g", {{"class", "series " + std::string(kind)}, {"data-series", path.name}});
  svg.Element("title", {}, fmt::format("{}: {} steps", path.name, path.points.size()));
  PathData d;
  for (const PathPoint& p : path.points) d.Point(a.x(p.x), a.y(p.y));
  Attrs attrs = {{"class", "path"}, {"d", d.str()}, {"fill", "none"}, {"stroke", style.color},
                 {"stroke-width", "2"}, {"stroke-linejoin", "round"}, {"clip-path", "url(#map-clip)"}};
  if (!style.dash.empty()) attrs.push_back({"stroke-dasharray", style.dash});
  svg.Empty("path", attrs);
  if (!path.points.empty()) {
    const PathPoint& end = path.points.back();
    DrawMarker(svg, style.marker, a.x(end.x), a.y(end.y), 9, style.color);
  }
  const std::vector<double> offsets = LateralOffsets(track, path.points);
  for (std::size_t i = 0; i < path.points.size(); ++i) {
    if (offsets[i] <= w) continue;
    const PathPoint& p = path.points[i];
    svg.Open("g", {{"class", "off-track"}});
    DrawMarker(svg, Marker::kCross, a.x(p.x), a.y(p.y), 12, "#c00000");
    svg.Close();
  }
  svg.Close();
}

}  // namespace

std::string TrajectoriesSvg(const sim::Track& track, const TrajectoryPlot& plot) {
  const double w = plot.lane_half_width;
  std::vector<const CandidatePath*> all;
  for (const auto& p : plot.paths) all.push_back(&p);
  if (plot.mpc) all.push_back(&*plot.mpc);
  double s_end = 30;
  Extent x, y;
  for (const CandidatePath* p : all) {
    s_end = std::max(s_end, ReachedArcLength(track, p->points) + 15);
    for (const PathPoint& pt : p->points) x.Add(pt.x), y.Add(pt.y);
  }
  AddTrackExtent(track, w, s_end, x, y);

  const std::string subtitle =
      fmt::format("track seed {} · {} candidates · lane half-width {} m · × = outside the lane", plot.seed,
                  plot.paths.size(), w);
  SvgWriter svg(kWidth, kHeight, "Trajectories on one track", subtitle);
  DrawTitle(svg, "Trajectories of every candidate on one track", subtitle);
  const Rect area{70, 56, 540, 380};
  const Axes a = MakeEqualAxes(area, x, y);
  DefineClip(svg, "map-clip", area);
  DrawAxes(svg, a, "x (m)", "y (m)");
  svg.Open("g", {{"clip-path", "url(#map-clip)"}});
  DrawTrack(svg, a, track, w, s_end);
  svg.Close();
  const sim::TrackPoint start = track.At(0);
  DrawMarker(svg, Marker::kCircle, a.x(start.x), a.y(start.y), 7, "#333333", false);

  std::vector<LegendEntry> legend;
  for (std::size_t i = 0; i < plot.paths.size(); ++i) {
    const SeriesStyle style = StyleFor(static_cast<int>(i));
    DrawPath(svg, a, track, w, plot.paths[i], style, "candidate");
    legend.push_back({plot.paths[i].name, style, Sample::kLineAndMarker});
  }
  if (plot.mpc) {
    const SeriesStyle style = MpcStyle();
    DrawPath(svg, a, track, w, *plot.mpc, style, "mpc");
    legend.push_back({"MPC reference", style, Sample::kLineAndMarker});
  }
  legend.push_back({"lane edge (±w)", {"#555555", "", Marker::kCircle}, Sample::kLine});
  legend.push_back({"outside the lane", {"#c00000", "", Marker::kCross}, Sample::kMarker});
  if (plot.paths.empty() && !plot.mpc) DrawNote(svg, area, "no trajectories");
  DrawLegend(svg, Rect{area.right() + 14, area.y, kWidth - area.right() - 22, area.h}, legend);
  return svg.Finish();
}

CandidatePath PathFromTrace(std::string name, const std::vector<sim::TraceRow>& trace) {
  CandidatePath p{std::move(name), {}};
  p.points.reserve(trace.size());
  for (const auto& row : trace) p.points.push_back({row.x, row.y});
  return p;
}

Result<std::vector<CandidatePath>> PathsFromJson(const nlohmann::json& doc) {
  if (!doc.is_object() || !doc.contains("paths") || !doc["paths"].is_array()) {
    return MakeError(ErrorKind::kInvalidArgument, "bad_plot_input", "trajectories: no \"paths\" array");
  }
  std::vector<CandidatePath> out;
  for (const auto& p : doc["paths"]) {
    const nlohmann::json& xs = ArrayOr(p, "x");
    const nlohmann::json& ys = ArrayOr(p, "y");
    if (xs.size() != ys.size()) {
      return MakeError(ErrorKind::kInvalidArgument, "bad_plot_input", "trajectories: x and y differ in length");
    }
    CandidatePath path{StringOr(p, "name", "?"), {}};
    for (std::size_t i = 0; i < xs.size(); ++i) path.points.push_back({NumberAt(xs, i), NumberAt(ys, i)});
    out.push_back(std::move(path));
  }
  return out;
}

}  // namespace ra::plots
