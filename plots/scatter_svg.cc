#include "plots/scatter_svg.h"

#include <algorithm>
#include <cmath>

#include "plots/axes.h"
#include "plots/series_style.h"
#include "plots/svg_writer.h"

namespace ra::plots {
namespace {

constexpr double kWidth = 640, kHeight = 560;
constexpr double kLeft = 80, kTop = 70, kPlot = 440;

}  // namespace

Result<std::string> ScatterSvg(const ScatterChart& chart) {
  if (chart.points.empty()) return MakeError(ErrorKind::kInvalidArgument, "bad_plot_input", "scatter: no points");
  Extent x, y;
  for (const ScatterPoint& p : chart.points) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y)) {
      return MakeError(ErrorKind::kInvalidArgument, "bad_plot_input", "scatter: point \"" + p.label + "\" is not finite");
    }
    x.Add(p.x);
    y.Add(p.y);
  }
  if (chart.diagonal) {
    // Both axes cover both ranges, so y = x runs corner to corner.
    x.Add(y.lo);
    x.Add(y.hi);
    y.Add(x.lo);
    y.Add(x.hi);
  }
  SvgWriter svg(kWidth, kHeight, chart.title, chart.subtitle);
  DrawTitle(svg, chart.title, chart.subtitle);
  const Axes axes = MakeAxes({kLeft, kTop, kPlot, kPlot}, x, y);
  DrawAxes(svg, axes, chart.x_label, chart.y_label);
  if (chart.diagonal) {
    const double lo = std::max(axes.x.d0(), axes.y.d0()), hi = std::min(axes.x.d1(), axes.y.d1());
    svg.Empty("line", {{"x1", Num(axes.x(lo))}, {"y1", Num(axes.y(lo))}, {"x2", Num(axes.x(hi))},
                       {"y2", Num(axes.y(hi))}, {"stroke", "#888888"}, {"stroke-dasharray", "4 4"}});
  }
  const SeriesStyle style = StyleFor(0);
  for (const ScatterPoint& p : chart.points) {
    const double px = axes.x(p.x), py = axes.y(p.y);
    DrawMarker(svg, style.marker, px, py, 8, style.color);
    svg.Label(px + 6, py - 4, Ellipsize(p.label, 24), "start", "point-label");
  }
  return svg.Finish();
}

}  // namespace ra::plots
