#include "plots/curve_svg.h"

#include <algorithm>

#include <fmt/format.h>

#include "plots/axes.h"
#include "plots/json_access.h"
#include "plots/legend.h"
#include "plots/series_style.h"
#include "plots/svg_writer.h"

namespace ra::plots {
namespace {

constexpr double kWidth = 800, kHeight = 500;
constexpr std::size_t kMaxRawPoints = 3000;  // raw markers drawn at most (every k-th beyond)

struct Panel {
  std::string y_label;
  std::vector<double> values;
  SeriesStyle style;
  std::string raw_name, smooth_name;
};

void DrawPanel(SvgWriter& svg, const Rect& area, const std::vector<double>& x, const Panel& p, int window,
               const Extent& xe, bool x_labels, const std::string& clip_id) {
  Extent ye;
  for (double v : p.values) ye.Add(v);
  if (!ye.any) ye = {0, 1, true};
  const Axes a = MakeAxes(area, xe, ye, 6, 4);
  DefineClip(svg, clip_id, area);
  DrawAxes(svg, a, x_labels ? "training step (environment steps)" : "", p.y_label);
  const std::size_t stride = std::max<std::size_t>(1, p.values.size() / kMaxRawPoints + 1);
  svg.Open("g", {{"class", "series raw"}, {"data-series", p.raw_name}, {"clip-path", "url(#" + clip_id + ")"}});
  for (std::size_t i = 0; i < p.values.size(); i += stride) {
    svg.Empty("circle", {{"cx", Num(a.x(x[i]))}, {"cy", Num(a.y(p.values[i]))}, {"r", "1.6"},
                         {"fill", p.style.color}, {"fill-opacity", "0.3"}});
  }
  svg.Close();
  const std::vector<double> smooth = MovingAverage(p.values, window);
  PathData d;
  for (std::size_t i = 0; i < smooth.size(); ++i) d.Point(a.x(x[i]), a.y(smooth[i]));
  svg.Open("g", {{"class", "series smoothed"}, {"data-series", p.smooth_name}, {"clip-path", "url(#" + clip_id + ")"}});
  Attrs attrs = {{"d", d.str()}, {"fill", "none"}, {"stroke", p.style.color}, {"stroke-width", "2.5"}};
  if (!p.style.dash.empty()) attrs.push_back({"stroke-dasharray", p.style.dash});
  svg.Empty("path", attrs);
  svg.Close();
}

}  // namespace

std::vector<double> MovingAverage(const std::vector<double>& values, int window) {
  std::vector<double> out(values.size());
  const std::size_t w = static_cast<std::size_t>(std::max(1, window));
  double sum = 0;
  for (std::size_t i = 0; i < values.size(); ++i) {
    sum += values[i];
    if (i >= w) sum -= values[i - w];
    out[i] = sum / static_cast<double>(std::min(i + 1, w));
  }
  return out;
}

int SmoothingWindow(std::size_t episodes) {
  return std::clamp(static_cast<int>(episodes / 20), 1, 100);
}

Result<LearningCurveData> CurveFromJson(const nlohmann::json& doc) {
  const nlohmann::json* curve = &doc;
  for (const char* key : {"curve", "learning_curve"}) {
    if (doc.is_object() && doc.contains(key) && doc[key].is_object()) curve = &doc[key];
  }
  if (!curve->is_object() || !curve->contains("episodes") || !(*curve)["episodes"].is_array()) {
    return MakeError(ErrorKind::kInvalidArgument, "bad_plot_input", "learning curve: no \"episodes\" array");
  }
  LearningCurveData data;
  for (const auto& e : (*curve)["episodes"]) {
    data.episodes.push_back({NumberOr(e, "step", 0), NumberOr(e, "steps", 0), NumberOr(e, "return", 0)});
  }
  return data;
}

std::string CurveSvg(const LearningCurveData& curve) {
  const int window = SmoothingWindow(curve.episodes.size());
  const std::string subtitle = fmt::format("{} episodes · points: each episode · lines: moving average of {}",
                                           curve.episodes.size(), window);
  const std::string title = curve.title.empty() ? std::string("Learning curve") : "Learning curve: " + curve.title;
  SvgWriter svg(kWidth, kHeight, title, subtitle);
  DrawTitle(svg, title, subtitle);
  std::vector<double> x;
  Panel steps{"episode steps", {}, StyleFor(0), "steps per episode", "steps (moving average)"};
  Panel ret{"episode return", {}, StyleFor(1), "return per episode", "return (moving average)"};
  Extent xe;
  xe.Add(0);
  for (const CurveEpisode& e : curve.episodes) {
    x.push_back(e.step);
    xe.Add(e.step);
    steps.values.push_back(e.steps);
    ret.values.push_back(e.ret);
  }
  DrawPanel(svg, Rect{80, 58, 530, 165}, x, steps, window, xe, false, "clip-steps");
  DrawPanel(svg, Rect{80, 262, 530, 165}, x, ret, window, xe, true, "clip-return");
  if (curve.episodes.empty()) DrawNote(svg, Rect{80, 58, 530, 370}, "no finished training episode yet");
  DrawLegend(svg, Rect{624, 58, 168, 120},
             {{"steps per episode", {steps.style.color, "", Marker::kCircle}, Sample::kMarker},
              {"steps (average)", steps.style, Sample::kLine},
              {"return per episode", {ret.style.color, "", Marker::kCircle}, Sample::kMarker},
              {"return (average)", ret.style, Sample::kLine}});
  return svg.Finish();
}

}  // namespace ra::plots
