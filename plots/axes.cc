#include "plots/axes.h"

#include <algorithm>
#include <cmath>

namespace ra::plots {
namespace {

constexpr const char* kAxisColor = "#333333";
constexpr const char* kGridColor = "#e3e3e3";

void DrawYSide(SvgWriter& svg, const Axes& a, std::string_view y_label) {
  svg.Open("g", {{"class", "axis y-axis"}});
  for (double v : a.yt.values) {
    const double py = a.y(v);
    svg.Empty("line", {{"x1", Num(a.area.x)}, {"x2", Num(a.area.right())}, {"y1", Num(py)},
                       {"y2", Num(py)}, {"stroke", kGridColor}});
    svg.Empty("line", {{"x1", Num(a.area.x - 5)}, {"x2", Num(a.area.x)}, {"y1", Num(py)},
                       {"y2", Num(py)}, {"stroke", kAxisColor}});
    svg.Label(a.area.x - 8, py + 4, TickLabel(v, a.yt.step), "end");
  }
  const double cy = a.area.y + a.area.h / 2;
  svg.Label(a.area.x - 48, cy, y_label, "middle", "axis-title", -90);
  svg.Close();
}

}  // namespace

Axes MakeAxes(const Rect& area, const Extent& x, const Extent& y, int x_ticks, int y_ticks) {
  Axes a;
  a.area = area;
  a.xt = NiceTicks(x.lo, x.hi, x_ticks);
  a.yt = NiceTicks(y.lo, y.hi, y_ticks);
  a.x = LinearScale(a.xt.lo, a.xt.hi, area.x, area.right());
  a.y = LinearScale(a.yt.lo, a.yt.hi, area.bottom(), area.y);
  return a;
}

Axes MakeEqualAxes(const Rect& area, const Extent& x, const Extent& y) {
  Ticks tx = NiceTicks(x.lo, x.hi, 8);
  Ticks ty = NiceTicks(y.lo, y.hi, 6);
  const double sx = area.w / (tx.hi - tx.lo);
  const double sy = area.h / (ty.hi - ty.lo);
  const double scale = std::min(sx, sy);  // px per metre
  Axes a;
  a.area = area;
  const double half_w = area.w / scale / 2, mid_x = (tx.lo + tx.hi) / 2;
  const double half_h = area.h / scale / 2, mid_y = (ty.lo + ty.hi) / 2;
  a.x = LinearScale(mid_x - half_w, mid_x + half_w, area.x, area.right());
  a.y = LinearScale(mid_y - half_h, mid_y + half_h, area.bottom(), area.y);
  // Ticks inside the widened domains, same spacing on both axes.
  const double step = std::max(tx.step, ty.step);
  auto inside = [step](double lo, double hi) {
    Ticks t = NiceTicks(lo, hi, 8);
    t.step = step;
    t.values.clear();
    for (double v = std::ceil(lo / step) * step; v <= hi + 1e-9; v += step) t.values.push_back(v);
    t.lo = lo;
    t.hi = hi;
    return t;
  };
  a.xt = inside(mid_x - half_w, mid_x + half_w);
  a.yt = inside(mid_y - half_h, mid_y + half_h);
  return a;
}

void DrawAxes(SvgWriter& svg, const Axes& a, std::string_view x_label, std::string_view y_label) {
  DrawYSide(svg, a, y_label);
  svg.Open("g", {{"class", "axis x-axis"}});
  for (double v : a.xt.values) {
    const double px = a.x(v);
    svg.Empty("line", {{"x1", Num(px)}, {"x2", Num(px)}, {"y1", Num(a.area.y)},
                       {"y2", Num(a.area.bottom())}, {"stroke", kGridColor}});
    svg.Empty("line", {{"x1", Num(px)}, {"x2", Num(px)}, {"y1", Num(a.area.bottom())},
                       {"y2", Num(a.area.bottom() + 5)}, {"stroke", kAxisColor}});
    svg.Label(px, a.area.bottom() + 18, TickLabel(v, a.xt.step), "middle");
  }
  svg.Label(a.area.x + a.area.w / 2, a.area.bottom() + 36, x_label, "middle", "axis-title");
  svg.Close();
  svg.Empty("rect", {{"x", Num(a.area.x)}, {"y", Num(a.area.y)}, {"width", Num(a.area.w)},
                     {"height", Num(a.area.h)}, {"fill", "none"}, {"stroke", kAxisColor}});
}

void DrawYAxis(SvgWriter& svg, const Axes& a, std::string_view y_label) {
  DrawYSide(svg, a, y_label);
  svg.Empty("line", {{"x1", Num(a.area.x)}, {"x2", Num(a.area.x)}, {"y1", Num(a.area.y)},
                     {"y2", Num(a.area.bottom())}, {"stroke", kAxisColor}});
  svg.Empty("line", {{"x1", Num(a.area.x)}, {"x2", Num(a.area.right())}, {"y1", Num(a.area.bottom())},
                     {"y2", Num(a.area.bottom())}, {"stroke", kAxisColor}});
}

bool DrawHorizontalLine(SvgWriter& svg, const Axes& a, double y, const std::string& color,
                        const std::string& dash, std::string_view series, std::string_view label) {
  const double lo = std::min(a.y.d0(), a.y.d1()), hi = std::max(a.y.d0(), a.y.d1());
  if (!(y >= lo && y <= hi)) return false;
  const double py = a.y(y);
  if (series.empty()) {
    svg.Open("g", {{"class", "guide"}});
  } else {
    svg.Open("g", {{"class", "series reference"}, {"data-series", std::string(series)}});
  }
  Attrs line = {{"x1", Num(a.area.x)}, {"x2", Num(a.area.right())}, {"y1", Num(py)},
                {"y2", Num(py)}, {"stroke", color}, {"stroke-width", "2"}};
  if (!dash.empty()) line.push_back({"stroke-dasharray", dash});
  svg.Empty("line", line);
  if (!label.empty()) svg.Label(a.area.right() - 4, py - 5, label, "end", "ref-label");
  svg.Close();
  return true;
}

void DrawTitle(SvgWriter& svg, std::string_view title, std::string_view subtitle) {
  svg.Element("text", {{"x", "16"}, {"y", "24"}, {"font-size", "16"}, {"font-weight", "bold"}}, title);
  if (!subtitle.empty()) {
    svg.Element("text", {{"x", "16"}, {"y", "42"}, {"fill", "#555555"}}, subtitle);
  }
}

void DefineClip(SvgWriter& svg, std::string_view id, const Rect& area) {
  svg.Open("defs");
  svg.Open("clipPath", {{"id", std::string(id)}});
  svg.Empty("rect", {{"x", Num(area.x)}, {"y", Num(area.y)}, {"width", Num(area.w)}, {"height", Num(area.h)}});
  svg.Close();
  svg.Close();
}

void DrawNote(SvgWriter& svg, const Rect& area, std::string_view text) {
  svg.Label(area.x + area.w / 2, area.y + area.h / 2, text, "middle", "note");
}

}  // namespace ra::plots
