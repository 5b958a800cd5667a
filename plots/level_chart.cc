#include "plots/level_chart.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "plots/axes.h"
#include "plots/svg_writer.h"

namespace ra::plots {
namespace {

constexpr double kLegendWidth = 230, kHeight = 500;
constexpr double kLeft = 80, kTop = 70, kPlotHeight = 360, kGap = 40;

Error BadInput(const std::string& message) {
  return MakeError(ErrorKind::kInvalidArgument, "bad_plot_input", "level chart: " + message).error();
}

Status CheckPanel(const LevelPanel& p) {
  if (p.levels.empty()) return std::unexpected(BadInput("panel \"" + p.title + "\" has no levels"));
  for (const LevelLine& l : p.lines) {
    const auto n = p.levels.size();
    if (l.mean.size() != n || (!l.lo.empty() && l.lo.size() != n) || (!l.hi.empty() && l.hi.size() != n)) {
      return std::unexpected(BadInput(fmt::format("line \"{}\" of panel \"{}\" does not have {} values", l.name,
                                                  p.title, n)));
    }
  }
  return {};
}

struct PanelLayout {
  Axes axes;
  double slot = 0, spread = 0;
  double X(std::size_t level, std::size_t line, std::size_t lines) const {
    const double centre = axes.area.x + slot * (static_cast<double>(level) + 0.5);
    return centre + spread * (static_cast<double>(line) - (static_cast<double>(lines) - 1) / 2);
  }
};

bool HasCi(const LevelLine& l, std::size_t k) {
  return !l.lo.empty() && !l.hi.empty() && std::isfinite(l.mean[k]) && std::isfinite(l.lo[k]) &&
         std::isfinite(l.hi[k]);
}

void DrawBand(SvgWriter& svg, const PanelLayout& p, const LevelLine& l, std::size_t li, std::size_t n) {
  const std::size_t levels = l.mean.size();
  for (std::size_t k = 0; k < levels;) {
    if (!HasCi(l, k)) { ++k; continue; }
    std::size_t end = k;
    while (end + 1 < levels && HasCi(l, end + 1)) ++end;
    if (end > k) {
      PathData band;
      for (std::size_t m = k; m <= end; ++m) band.Point(p.X(m, li, n), p.axes.y(l.hi[m]));
      for (std::size_t m = end + 1; m-- > k;) band.LineTo(p.X(m, li, n), p.axes.y(l.lo[m]));
      band.Close();
      svg.Empty("path", {{"class", "ci-band"}, {"d", band.str()}, {"fill", l.style.color}, {"fill-opacity", "0.10"},
                         {"stroke", "none"}});
    }
    k = end + 1;
  }
  PathData whiskers;
  for (std::size_t k = 0; k < levels; ++k) {
    if (!HasCi(l, k)) continue;
    const double x = p.X(k, li, n);
    whiskers.MoveTo(x, p.axes.y(l.lo[k])), whiskers.LineTo(x, p.axes.y(l.hi[k]));
    whiskers.MoveTo(x - 3, p.axes.y(l.lo[k])), whiskers.LineTo(x + 3, p.axes.y(l.lo[k]));
    whiskers.MoveTo(x - 3, p.axes.y(l.hi[k])), whiskers.LineTo(x + 3, p.axes.y(l.hi[k]));
  }
  if (!whiskers.empty()) {
    svg.Empty("path", {{"class", "whisker"}, {"d", whiskers.str()}, {"stroke", l.style.color}, {"stroke-width", "1"},
                       {"fill", "none"}});
  }
}

void DrawLine(SvgWriter& svg, const PanelLayout& p, const LevelPanel& panel, std::size_t li) {
  const LevelLine& l = panel.lines[li];
  const std::size_t n = panel.lines.size();
  svg.Open("g", {{"class", "series"}, {"data-series", l.name}});
  svg.Element("title", {}, l.name);
  DrawBand(svg, p, l, li, n);
  PathData d;
  for (std::size_t k = 0; k < l.mean.size(); ++k) {
    d.Point(p.X(k, li, n), std::isfinite(l.mean[k]) ? p.axes.y(l.mean[k]) : kAbsent);
  }
  Attrs line = {{"class", "mean-line"}, {"d", d.str()}, {"fill", "none"}, {"stroke", l.style.color},
                {"stroke-width", l.hollow ? "1.6" : "2.2"}};
  if (!l.style.dash.empty()) line.push_back({"stroke-dasharray", l.style.dash});
  if (!d.empty()) svg.Empty("path", line);
  for (std::size_t k = 0; k < l.mean.size(); ++k) {
    if (!std::isfinite(l.mean[k])) continue;
    svg.Open("g", {{"class", "point"}});
    svg.Element("title", {},
                HasCi(l, k) ? fmt::format("{} at {}: mean {:.1f}, 95 % CI [{:.1f}, {:.1f}]", l.name, panel.levels[k],
                                          l.mean[k], l.lo[k], l.hi[k])
                            : fmt::format("{} at {}: mean {:.1f}", l.name, panel.levels[k], l.mean[k]));
    DrawMarker(svg, l.style.marker, p.X(k, li, n), p.axes.y(l.mean[k]), 9, l.style.color, !l.hollow);
    svg.Close();
  }
  svg.Close();
}

void DrawLevels(SvgWriter& svg, const PanelLayout& p, const LevelPanel& panel) {
  const Rect& area = p.axes.area;
  svg.Open("g", {{"class", "axis x-axis"}});
  for (std::size_t k = 0; k < panel.levels.size(); ++k) {
    const double x = area.x + p.slot * (static_cast<double>(k) + 0.5);
    svg.Empty("line", {{"x1", Num(x)}, {"x2", Num(x)}, {"y1", Num(area.y)}, {"y2", Num(area.bottom())},
                       {"stroke", "#e3e3e3"}});
    svg.Empty("line", {{"x1", Num(x)}, {"x2", Num(x)}, {"y1", Num(area.bottom())}, {"y2", Num(area.bottom() + 5)},
                       {"stroke", "#333333"}});
    svg.Label(x, area.bottom() + 18, panel.levels[k], "middle");
  }
  svg.Label(area.x + area.w / 2, area.bottom() + 36, panel.x_title, "middle", "axis-title");
  svg.Close();
}

Extent YExtent(const LevelChart& chart) {
  Extent y;
  y.Add(0);
  y.Add(chart.ceiling);
  for (const LevelPanel& p : chart.panels) {
    for (const LevelLine& l : p.lines) {
      for (std::size_t k = 0; k < l.mean.size(); ++k) {
        y.Add(l.mean[k]);
        if (!l.hi.empty()) y.Add(l.hi[k]);
      }
    }
  }
  return y;
}

}  // namespace

Result<std::string> LevelChartSvg(const LevelChart& chart) {
  if (chart.panels.empty()) return std::unexpected(BadInput("no panels"));
  for (const LevelPanel& p : chart.panels) RA_TRY(CheckPanel(p));
  const double panels = static_cast<double>(chart.panels.size());
  const double panel_width = chart.panels.size() == 1 ? 460 : 330;  // px per panel
  const double width = kLeft + panels * panel_width + (panels - 1) * kGap + kLegendWidth + 20;
  SvgWriter svg(width, kHeight, chart.title, chart.subtitle);
  DrawTitle(svg, chart.title, chart.subtitle);
  const Extent y = YExtent(chart);
  for (std::size_t i = 0; i < chart.panels.size(); ++i) {
    const LevelPanel& panel = chart.panels[i];
    const Rect area{kLeft + static_cast<double>(i) * (panel_width + kGap), kTop, panel_width, kPlotHeight};
    PanelLayout p;
    p.axes = MakeAxes(area, Extent{0, 1, true}, y, 2, 6);
    p.slot = area.w / static_cast<double>(panel.levels.size());
    const std::size_t n = panel.lines.size();
    p.spread = n > 1 ? std::min(6.0, p.slot * 0.5 / static_cast<double>(n)) : 0;
    svg.Open("g", {{"class", "panel"}, {"data-panel", panel.title}});
    svg.Label(area.x + area.w / 2, area.y - 8, panel.title, "middle", "panel-title");
    DrawYAxis(svg, p.axes, i == 0 ? chart.y_title : "");
    DrawLevels(svg, p, panel);
    if (std::isfinite(chart.ceiling)) {
      const SeriesStyle c = CeilingStyle();
      svg.Open("g", {{"class", "guide ceiling"}});
      svg.Empty("line", {{"x1", Num(area.x)}, {"x2", Num(area.right())}, {"y1", Num(p.axes.y(chart.ceiling))},
                         {"y2", Num(p.axes.y(chart.ceiling))}, {"stroke", c.color}, {"stroke-dasharray", c.dash}});
      svg.Close();
    }
    if (panel.lines.empty()) DrawNote(svg, area, "no data");
    // Last first, so the first line is drawn on top.
    for (std::size_t li = n; li-- > 0;) DrawLine(svg, p, panel, li);
    svg.Close();
  }
  const double legend_x = width - kLegendWidth - 12;
  DrawLegend(svg, Rect{legend_x, kTop, kLegendWidth, kPlotHeight}, chart.legend);
  return svg.Finish();
}

}  // namespace ra::plots
