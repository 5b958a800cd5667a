#include "plots/mpc_svg.h"

#include <algorithm>

#include <fmt/format.h>

#include "plots/axes.h"
#include "plots/json_access.h"
#include "plots/legend.h"
#include "plots/series_style.h"
#include "plots/svg_writer.h"
#include "plots/track_map.h"

namespace ra::plots {
namespace {

constexpr double kWidth = 800, kHeight = 500;

// A time-series panel with a ±limit band.
void DrawSignal(SvgWriter& svg, const Rect& area, const MpcPlotData& data, double MpcSample::*field,
                double limit, std::string_view y_label, std::string_view series, const SeriesStyle& style,
                const std::string& clip_id) {
  Extent te, ve;
  te.Add(0);
  ve.Add(-limit), ve.Add(limit);
  for (const MpcSample& s : data.trajectory) te.Add(s.t), ve.Add(s.*field);
  const Axes a = MakeAxes(area, te, ve, 5, 4);
  DefineClip(svg, clip_id, area);
  DrawAxes(svg, a, "step", y_label);
  for (double v : {-limit, limit}) {
    DrawHorizontalLine(svg, a, v, "#555555", "5 3", "", "");
  }
  PathData d;
  for (const MpcSample& s : data.trajectory) d.Point(a.x(s.t), a.y(s.*field));
  svg.Open("g", {{"class", "series signal"}, {"data-series", std::string(series)}, {"clip-path", "url(#" + clip_id + ")"}});
  Attrs attrs = {{"d", d.str()}, {"fill", "none"}, {"stroke", style.color}, {"stroke-width", "2"}};
  if (!style.dash.empty()) attrs.push_back({"stroke-dasharray", style.dash});
  svg.Empty("path", attrs);
  svg.Close();
}

}  // namespace

Result<MpcPlotData> MpcFromJson(const nlohmann::json& doc) {
  const nlohmann::json* r = &doc;
  for (const char* key : {"mpc", "result"}) {
    if (doc.is_object() && doc.contains(key) && doc[key].is_object() && doc[key].contains("trajectory")) r = &doc[key];
  }
  if (!r->is_object() || !r->contains("trajectory") || !(*r)["trajectory"].is_array()) {
    return MakeError(ErrorKind::kInvalidArgument, "bad_plot_input", "mpc plot: no \"trajectory\" array");
  }
  MpcPlotData data;
  data.status = StringOr(*r, "status", "");
  data.steps_in_lane = static_cast<int>(NumberOr(*r, "steps_in_lane", -1));
  for (const auto& s : (*r)["trajectory"]) {
    data.trajectory.push_back({NumberOr(s, "t", 0), NumberOr(s, "x"), NumberOr(s, "y"), NumberOr(s, "d"),
                               NumberOr(s, "delta")});
  }
  return data;
}

std::string MpcSvg(const sim::Track& track, const MpcPlotData& data) {
  const double w = data.lane_half_width;
  std::string subtitle = fmt::format("track seed {} · {} steps", data.seed, data.trajectory.size());
  if (!data.status.empty()) subtitle += " · solver status " + data.status;
  if (data.steps_in_lane >= 0) subtitle += fmt::format(" · {} steps in lane", data.steps_in_lane);
  SvgWriter svg(kWidth, kHeight, "MPC reference trajectory", subtitle);
  DrawTitle(svg, "MPC reference trajectory", subtitle);

  std::vector<PathPoint> points;
  for (const MpcSample& s : data.trajectory) points.push_back({s.x, s.y});
  const double s_end = std::max(30.0, ReachedArcLength(track, points) + 15);
  Extent x, y;
  for (const PathPoint& p : points) x.Add(p.x), y.Add(p.y);
  AddTrackExtent(track, w, s_end, x, y);
  const Rect map{70, 54, 540, 230};
  const Axes a = MakeEqualAxes(map, x, y);
  DefineClip(svg, "map-clip", map);
  DrawAxes(svg, a, "x (m)", "y (m)");
  svg.Open("g", {{"clip-path", "url(#map-clip)"}});
  DrawTrack(svg, a, track, w, s_end);
  svg.Close();
  const SeriesStyle path_style = MpcStyle();
  PathData d;
  for (const PathPoint& p : points) d.Point(a.x(p.x), a.y(p.y));
  svg.Open("g", {{"class", "series mpc"}, {"data-series", "mpc path"}, {"clip-path", "url(#map-clip)"}});
  svg.Empty("path", {{"d", d.str()}, {"fill", "none"}, {"stroke", path_style.color}, {"stroke-width", "2"}});
  if (!points.empty()) DrawMarker(svg, path_style.marker, a.x(points.back().x), a.y(points.back().y), 10, path_style.color);
  svg.Close();
  if (points.empty()) DrawNote(svg, map, "no trajectory (the solve produced none)");

  const SeriesStyle d_style = StyleFor(0), delta_style = StyleFor(1);
  DrawSignal(svg, Rect{70, 340, 290, 110}, data, &MpcSample::d, w, "d (m)", "d", d_style, "clip-d");
  DrawSignal(svg, Rect{470, 340, 300, 110}, data, &MpcSample::delta, data.delta_max, "\xCE\xB4 (rad)", "delta",
             delta_style, "clip-delta");
  DrawLegend(svg, Rect{624, 54, 168, 100},
             {{"MPC path", path_style, Sample::kLineAndMarker},
              {"lane edge / limit", {"#555555", "5 3", Marker::kCircle}, Sample::kLine},
              {"d(t), offset", d_style, Sample::kLine},
              {"\xCE\xB4(t), steering", delta_style, Sample::kLine}});
  return svg.Finish();
}

}  // namespace ra::plots
