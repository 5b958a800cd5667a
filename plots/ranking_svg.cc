#include "plots/ranking_svg.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include <fmt/format.h>

#include "plots/axes.h"
#include "plots/json_access.h"
#include "plots/legend.h"
#include "plots/series_style.h"
#include "plots/svg_writer.h"

namespace ra::plots {
namespace {

constexpr double kWidth = 800, kHeight = 500;

struct Bar {
  std::string name;
  int rank = 0;
  double mean = kAbsent, lo = kAbsent, hi = kAbsent;
  double success = kAbsent;
  double mpc = kAbsent;  // MPC reference steps for this row, if given
  bool separated = true;
};

// A steps figure given as a number or as {mean_steps | steps_in_lane | steps}.
double StepsOf(const nlohmann::json& j) {
  if (j.is_number()) return j.get<double>();
  for (const char* key : {"mean_steps", "steps_in_lane", "steps"}) {
    if (double v = NumberOr(j, key); std::isfinite(v)) return v;
  }
  return kAbsent;
}

std::vector<Bar> ReadBars(const nlohmann::json& ranking) {
  std::vector<Bar> bars;
  for (const auto& row : ranking) {
    Bar b;
    b.name = StringOr(row, "name", "?");
    b.rank = static_cast<int>(NumberOr(row, "rank", static_cast<double>(bars.size() + 1)));
    b.mean = NumberOr(row, "mean_steps");
    const nlohmann::json& ci = row.is_object() && row.contains("ci95") ? row["ci95"] : nlohmann::json();
    b.lo = NumberAt(ci, 0);
    b.hi = NumberAt(ci, 1);
    b.success = NumberOr(row, "success_rate");
    b.separated = BoolOr(row, "separated_from_next", true);
    if (row.is_object() && row.contains("mpc")) b.mpc = StepsOf(row["mpc"]);
    bars.push_back(std::move(b));
  }
  return bars;
}

struct RefLine {
  std::string name;
  double steps;
  SeriesStyle style;
};

std::vector<RefLine> ReadReferences(const nlohmann::json& report) {
  std::vector<RefLine> refs;
  int other = 1;
  for (const auto& r : ArrayOr(report, "references")) {
    const std::string name = StringOr(r, "name", "reference");
    const double steps = NumberOr(r, "mean_steps");
    if (!std::isfinite(steps)) continue;
    SeriesStyle style = name == "hold"           ? HoldStyle()
                        : name == "pure-pursuit" ? PurePursuitStyle()
                                                 : StyleFor(other++);
    refs.push_back({name, steps, style});
  }
  if (report.is_object() && report.contains("mpc")) {
    if (double s = StepsOf(report["mpc"]); std::isfinite(s)) refs.push_back({"MPC reference", s, MpcStyle()});
  }
  return refs;
}

void DrawBar(SvgWriter& svg, const Axes& a, const Bar& b, double cx, double width, const SeriesStyle& style) {
  const std::string tip = fmt::format("{}. {}: mean {:.1f} steps, 95 % CI [{:.1f}, {:.1f}], success {:.0f} %",
                                      b.rank, b.name, b.mean, b.lo, b.hi, 100 * b.success);
  svg.Open("g", {{"class", "bar"}, {"data-name", b.name}});
  svg.Element("title", {}, tip);
  if (std::isfinite(b.mean)) {
    const double top = a.y(std::max(b.mean, a.yt.lo)), base = a.y(std::max(0.0, a.yt.lo));
    svg.Empty("rect", {{"x", Num(cx - width / 2)}, {"y", Num(top)}, {"width", Num(width)},
                       {"height", Num(std::max(0.0, base - top))}, {"fill", style.color},
                       {"fill-opacity", "0.75"}, {"stroke", "#1b3a57"}});
  }
  if (std::isfinite(b.lo) && std::isfinite(b.hi)) {
    const double y0 = a.y(b.lo), y1 = a.y(b.hi), cap = std::min(10.0, width / 3);
    PathData p;
    p.MoveTo(cx, y0), p.LineTo(cx, y1);
    p.MoveTo(cx - cap, y0), p.LineTo(cx + cap, y0);
    p.MoveTo(cx - cap, y1), p.LineTo(cx + cap, y1);
    svg.Empty("path", {{"class", "whisker"}, {"d", p.str()}, {"stroke", "#111111"}, {"stroke-width", "1.5"},
                       {"fill", "none"}});
  }
  svg.Close();
}

void DrawCategoryLabels(SvgWriter& svg, const Axes& a, const std::vector<Bar>& bars, double slot) {
  const bool rotate = bars.size() > 6;
  const int max_chars = rotate ? 18 : std::max(4, static_cast<int>(slot / 7));
  svg.Open("g", {{"class", "axis x-axis"}});
  for (std::size_t i = 0; i < bars.size(); ++i) {
    const double cx = a.area.x + slot * (static_cast<double>(i) + 0.5);
    const std::string text = std::to_string(bars[i].rank) + ". " + Ellipsize(bars[i].name, max_chars);
    if (rotate) {
      svg.Label(cx + 4, a.area.bottom() + 14, text, "end", "", -35);
    } else {
      svg.Label(cx, a.area.bottom() + 18, text, "middle");
    }
  }
  svg.Close();
}

}  // namespace

Result<std::string> RankingSvg(const nlohmann::json& report) {
  if (!report.is_object() || !report.contains("ranking") || !report["ranking"].is_array()) {
    return MakeError(ErrorKind::kInvalidArgument, "bad_plot_input", "ranking plot: the report has no \"ranking\" array");
  }
  const std::vector<Bar> bars = ReadBars(report["ranking"]);
  const std::vector<RefLine> refs = ReadReferences(report);
  const nlohmann::json& config = ObjectOr(report, "config");
  const double max_steps = NumberOr(ObjectOr(config, "env"), "max_steps");
  const nlohmann::json& tracks = ObjectOr(config, "tracks");

  Extent y;
  y.Add(0);
  for (const Bar& b : bars) y.Add(b.mean), y.Add(b.hi), y.Add(b.mpc);
  for (const RefLine& r : refs) y.Add(r.steps);
  y.Add(max_steps);

  const std::string subtitle = fmt::format(
      "{} candidates · {} tracks from seed {} · bars: mean, whiskers: 95 % CI", bars.size(),
      ScalarText(tracks, "count"), ScalarText(tracks, "seed"));
  SvgWriter svg(kWidth, kHeight, "Ranking: mean steps before leaving the lane", subtitle);
  DrawTitle(svg, "Mean steps before leaving the lane, per candidate", subtitle);
  const Rect area{80, 60, 530, bars.size() > 6 ? 300.0 : 370.0};
  const Axes a = MakeAxes(area, Extent{0, 1, true}, y, 2, 6);
  DrawYAxis(svg, a, "steps before leaving the lane");
  if (bars.empty()) DrawNote(svg, area, "no candidates in this report");

  const double slot = area.w / static_cast<double>(std::max<std::size_t>(1, bars.size()));
  const double width = std::min(64.0, slot * 0.6);
  const SeriesStyle bar_style = StyleFor(0);
  svg.Open("g", {{"class", "series bars"}, {"data-series", "mean steps"}});
  for (std::size_t i = 0; i < bars.size(); ++i) {
    DrawBar(svg, a, bars[i], area.x + slot * (static_cast<double>(i) + 0.5), width, bar_style);
  }
  svg.Close();
  bool any_unseparated = false;
  for (std::size_t i = 0; i + 1 < bars.size(); ++i) {
    if (bars[i].separated) continue;
    any_unseparated = true;
    svg.Label(area.x + slot * static_cast<double>(i + 1), area.bottom() - 6, "\xE2\x89\x88", "middle", "not-separated");
  }
  DrawCategoryLabels(svg, a, bars, slot);

  std::vector<LegendEntry> legend = {{"mean, 95 % CI", bar_style, Sample::kBar}};
  if (std::isfinite(max_steps)) {
    const SeriesStyle c = CeilingStyle();
    svg.Open("g", {{"class", "guide ceiling"}});
    svg.Empty("line", {{"x1", Num(area.x)}, {"x2", Num(area.right())}, {"y1", Num(a.y(max_steps))},
                       {"y2", Num(a.y(max_steps))}, {"stroke", c.color}, {"stroke-dasharray", c.dash}});
    svg.Close();
    legend.push_back({fmt::format("max_steps = {}", max_steps), c, Sample::kLine});
  }
  for (const RefLine& r : refs) {
    DrawHorizontalLine(svg, a, r.steps, r.style.color, r.style.dash, r.name, fmt::format("{} {:.1f}", r.name, r.steps));
    legend.push_back({r.name, r.style, Sample::kLine});
  }
  if (std::any_of(bars.begin(), bars.end(), [](const Bar& b) { return std::isfinite(b.mpc); })) {
    const SeriesStyle m = MpcStyle();
    svg.Open("g", {{"class", "series mpc"}, {"data-series", "mpc"}});
    for (std::size_t i = 0; i < bars.size(); ++i) {
      if (std::isfinite(bars[i].mpc)) DrawMarker(svg, m.marker, area.x + slot * (static_cast<double>(i) + 0.5), a.y(bars[i].mpc), 12, m.color);
    }
    svg.Close();
    legend.push_back({"MPC reference", m, Sample::kMarker});
  }
  if (any_unseparated) legend.push_back({"\xE2\x89\x88 not separated", CeilingStyle(), Sample::kText});
  DrawLegend(svg, Rect{area.right() + 14, area.y, kWidth - area.right() - 22, 200}, legend);
  return svg.Finish();
}

}  // namespace ra::plots
