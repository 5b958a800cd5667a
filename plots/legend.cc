#include "plots/legend.h"

#include <algorithm>

#include <fmt/format.h>

namespace ra::plots {

void DrawLegend(SvgWriter& svg, const Rect& box, const std::vector<LegendEntry>& entries) {
  if (entries.empty()) return;
  constexpr double kRow = 18;
  const int capacity = std::max(1, static_cast<int>((box.h - 8) / kRow));
  const int n = static_cast<int>(entries.size());
  const int shown = n <= capacity ? n : capacity - 1;
  const double height = (shown + (shown < n ? 1 : 0)) * kRow + 8;
  const int max_chars = std::max(4, static_cast<int>((box.w - 44) / 6.6));
  svg.Open("g", {{"class", "legend"}});
  svg.Empty("rect", {{"x", Num(box.x)}, {"y", Num(box.y)}, {"width", Num(box.w)}, {"height", Num(height)},
                     {"fill", "#ffffff"}, {"fill-opacity", "0.9"}, {"stroke", "#bbbbbb"}});
  for (int i = 0; i < shown; ++i) {
    const LegendEntry& e = entries[static_cast<std::size_t>(i)];
    const double cy = box.y + 4 + kRow * i + kRow / 2;
    const double x0 = box.x + 6;
    if (e.sample == Sample::kBar) {
      svg.Empty("rect", {{"x", Num(x0 + 4)}, {"y", Num(cy - 6)}, {"width", "20"}, {"height", "12"},
                         {"fill", e.style.color}, {"fill-opacity", "0.75"}, {"stroke", "#333333"}});
    }
    if (e.sample == Sample::kLine || e.sample == Sample::kLineAndMarker) {
      Attrs a = {{"x1", Num(x0)}, {"x2", Num(x0 + 28)}, {"y1", Num(cy)}, {"y2", Num(cy)},
                 {"stroke", e.style.color}, {"stroke-width", "2"}};
      if (!e.style.dash.empty()) a.push_back({"stroke-dasharray", e.style.dash});
      svg.Empty("line", a);
    }
    if (e.sample == Sample::kMarker || e.sample == Sample::kLineAndMarker) DrawMarker(svg, e.style.marker, x0 + 14, cy, 8, e.style.color, !e.hollow);
    svg.Label(x0 + 34, cy + 4, Ellipsize(e.label, max_chars));
  }
  if (shown < n) {
    svg.Label(box.x + 40, box.y + 4 + kRow * shown + kRow / 2 + 4, fmt::format("+{} more", n - shown));
  }
  svg.Close();
}

}  // namespace ra::plots
