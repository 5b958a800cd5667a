#include "plots/ladder_svg.h"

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

struct LevelPoint {
  double mean = kAbsent, lo = kAbsent, hi = kAbsent;
  double success = kAbsent;
  bool skipped = false;
};

struct CandidateLine {
  std::string name;
  double auc = kAbsent, auc_lo = kAbsent, auc_hi = kAbsent;
  bool upper_bound = false;
  std::string hardest_passed, stopped_after;  // level text, "" when null
  std::vector<LevelPoint> points;             // one per ladder level
};

Error BadInput(const std::string& message) {
  return MakeError(ErrorKind::kInvalidArgument, "bad_plot_input", "ladder plot: " + message).error();
}

std::string LevelText(const nlohmann::json& v) {
  if (v.is_number()) return fmt::format("{:g}", v.get<double>());
  return v.is_null() ? "" : v.dump();
}

// The x axis title, with the direction of difficulty (iterations get easier to the right).
std::string AxisTitle(const std::string& axis) {
  if (axis == "speed") return "speed (m/s) \xE2\x80\x94 harder \xE2\x86\x92";
  if (axis == "iterations") return "\xE2\x86\x90 harder \xE2\x80\x94 search iterations per decision (K)";
  if (axis == "lane_half_width") return "lane half-width w (m) \xE2\x80\x94 harder \xE2\x86\x92";
  return axis;
}

// A skipped level carries the steps of the level the candidate clearly failed forward
// (what the area metric assumes); NaN when that level cannot be found.
void CarryForward(CandidateLine& c, const std::vector<std::string>& levels) {
  const auto it = std::find(levels.begin(), levels.end(), c.stopped_after);
  const double carried = it == levels.end() ? kAbsent : c.points[static_cast<std::size_t>(it - levels.begin())].mean;
  for (LevelPoint& p : c.points) {
    if (p.skipped) p.mean = carried;
  }
}

Result<CandidateLine> ReadCandidate(const nlohmann::json& j, const std::vector<std::string>& levels) {
  if (!j.is_object()) return std::unexpected(BadInput("a candidate is not an object"));
  CandidateLine c;
  c.name = StringOr(j, "name", "?");
  const nlohmann::json& rows = ArrayOr(j, "levels");
  if (rows.size() != levels.size()) {
    return std::unexpected(BadInput(fmt::format("candidate \"{}\" has {} level rows for {} levels", c.name,
                                                rows.size(), levels.size())));
  }
  c.auc = NumberOr(j, "auc");
  const nlohmann::json& ci = j.contains("auc_ci95") ? j["auc_ci95"] : nlohmann::json();
  c.auc_lo = NumberAt(ci, 0), c.auc_hi = NumberAt(ci, 1);
  c.upper_bound = BoolOr(j, "auc_is_upper_bound");
  c.hardest_passed = j.contains("hardest_passed") ? LevelText(j["hardest_passed"]) : "";
  c.stopped_after = j.contains("stopped_after") ? LevelText(j["stopped_after"]) : "";
  for (const auto& row : rows) {
    if (!row.is_object()) return std::unexpected(BadInput("a level row of \"" + c.name + "\" is not an object"));
    LevelPoint p;
    p.skipped = BoolOr(row, "skipped");
    if (!p.skipped) {
      p.mean = NumberOr(row, "mean_steps");
      const nlohmann::json& rci = row.contains("ci95") ? row["ci95"] : nlohmann::json();
      p.lo = NumberAt(rci, 0), p.hi = NumberAt(rci, 1);
      p.success = NumberOr(row, "success_rate");
    }
    c.points.push_back(p);
  }
  CarryForward(c, levels);
  return c;
}

struct Layout {
  Axes axes;
  double slot = 0;    // px per level
  double spread = 0;  // px between candidates' x offsets (tied lines stay visible)
  double X(std::size_t level, std::size_t candidate, std::size_t candidates) const {
    const double centre = axes.area.x + slot * (static_cast<double>(level) + 0.5);
    return centre + spread * (static_cast<double>(candidate) - (static_cast<double>(candidates) - 1) / 2);
  }
};

// The CI band over each run of consecutive measured levels, and a whisker per level (a
// band of one level has no width).
void DrawBand(SvgWriter& svg, const Layout& l, const CandidateLine& c, std::size_t ci, std::size_t n,
              const SeriesStyle& style) {
  const auto& pts = c.points;
  auto has_ci = [&](std::size_t k) { return !pts[k].skipped && std::isfinite(pts[k].lo) && std::isfinite(pts[k].hi); };
  for (std::size_t k = 0; k < pts.size();) {
    if (!has_ci(k)) { ++k; continue; }
    std::size_t end = k;
    while (end + 1 < pts.size() && has_ci(end + 1)) ++end;
    if (end > k) {
      PathData band;
      for (std::size_t m = k; m <= end; ++m) band.Point(l.X(m, ci, n), l.axes.y(pts[m].hi));
      for (std::size_t m = end + 1; m-- > k;) band.LineTo(l.X(m, ci, n), l.axes.y(pts[m].lo));
      band.Close();
      svg.Empty("path", {{"class", "ci-band"}, {"d", band.str()}, {"fill", style.color}, {"fill-opacity", "0.14"},
                         {"stroke", "none"}});
    }
    k = end + 1;
  }
  PathData whiskers;
  for (std::size_t k = 0; k < pts.size(); ++k) {
    if (!has_ci(k)) continue;
    const double x = l.X(k, ci, n);
    whiskers.MoveTo(x, l.axes.y(pts[k].lo)), whiskers.LineTo(x, l.axes.y(pts[k].hi));
    whiskers.MoveTo(x - 3, l.axes.y(pts[k].lo)), whiskers.LineTo(x + 3, l.axes.y(pts[k].lo));
    whiskers.MoveTo(x - 3, l.axes.y(pts[k].hi)), whiskers.LineTo(x + 3, l.axes.y(pts[k].hi));
  }
  if (!whiskers.empty()) {
    svg.Empty("path", {{"class", "whisker"}, {"d", whiskers.str()}, {"stroke", style.color}, {"stroke-width", "1"},
                       {"fill", "none"}});
  }
}

void DrawCandidate(SvgWriter& svg, const Layout& l, const CandidateLine& c, std::size_t ci, std::size_t n,
                   const std::vector<std::string>& levels, const SeriesStyle& style) {
  svg.Open("g", {{"class", "series candidate"}, {"data-series", c.name}});
  svg.Element("title", {},
              fmt::format("{}: area {}{:.3f}, 95 % CI [{:.3f}, {:.3f}]; hardest level passed: {}", c.name,
                          c.upper_bound ? "\xE2\x89\xA4 " : "", c.auc, c.auc_lo, c.auc_hi,
                          c.hardest_passed.empty() ? "none" : c.hardest_passed));
  DrawBand(svg, l, c, ci, n, style);
  const double floor_y = l.axes.y(std::max(0.0, l.axes.yt.lo));
  auto y_of = [&](const LevelPoint& p) { return std::isfinite(p.mean) ? l.axes.y(p.mean) : floor_y; };
  PathData measured, carried;
  for (std::size_t k = 0; k < c.points.size(); ++k) {
    const LevelPoint& p = c.points[k];
    const double x = l.X(k, ci, n);
    if (p.skipped) {
      // From the last drawn point (the failed level) through every skipped one.
      if (carried.empty() && k > 0 && !c.points[k - 1].skipped) carried.MoveTo(l.X(k - 1, ci, n), y_of(c.points[k - 1]));
      carried.Point(x, y_of(p));
      measured.Point(kAbsent, kAbsent);
    } else {
      measured.Point(x, y_of(p));
      carried.Point(kAbsent, kAbsent);
    }
  }
  Attrs line = {{"class", "mean-line"}, {"d", measured.str()}, {"fill", "none"}, {"stroke", style.color},
                {"stroke-width", "2.2"}};
  if (!style.dash.empty()) line.push_back({"stroke-dasharray", style.dash});
  if (!measured.empty()) svg.Empty("path", line);
  if (!carried.empty()) {
    svg.Empty("path", {{"class", "skipped-line"}, {"d", carried.str()}, {"fill", "none"}, {"stroke", style.color},
                       {"stroke-width", "1.2"}, {"stroke-dasharray", "1 4"}});
  }
  for (std::size_t k = 0; k < c.points.size(); ++k) {
    const LevelPoint& p = c.points[k];
    svg.Open("g", {{"class", p.skipped ? "skipped" : "point"}});
    svg.Element("title", {},
                p.skipped ? fmt::format("{} at {}: skipped (clearly failed {}; steps carried forward)", c.name,
                                        levels[k], c.stopped_after)
                          : fmt::format("{} at {}: mean {:.1f} steps, 95 % CI [{:.1f}, {:.1f}], success {:.0f} %",
                                        c.name, levels[k], p.mean, p.lo, p.hi, 100 * p.success));
    DrawMarker(svg, style.marker, l.X(k, ci, n), y_of(p), 9, style.color, !p.skipped);
    svg.Close();
  }
  svg.Close();
}

void DrawLevelAxis(SvgWriter& svg, const Layout& l, const std::vector<std::string>& levels, const std::string& axis) {
  const Rect& area = l.axes.area;
  svg.Open("g", {{"class", "axis x-axis"}});
  for (std::size_t k = 0; k < levels.size(); ++k) {
    const double x = area.x + l.slot * (static_cast<double>(k) + 0.5);
    svg.Empty("line", {{"x1", Num(x)}, {"x2", Num(x)}, {"y1", Num(area.y)}, {"y2", Num(area.bottom())},
                       {"stroke", "#e3e3e3"}});
    svg.Empty("line", {{"x1", Num(x)}, {"x2", Num(x)}, {"y1", Num(area.bottom())}, {"y2", Num(area.bottom() + 5)},
                       {"stroke", "#333333"}});
    svg.Label(x, area.bottom() + 18, levels[k], "middle");
  }
  svg.Label(area.x + area.w / 2, area.bottom() + 36, AxisTitle(axis), "middle", "axis-title");
  svg.Close();
}

std::vector<LegendEntry> Legend(const std::vector<CandidateLine>& lines, const nlohmann::json& separated,
                                double max_steps) {
  std::vector<LegendEntry> legend;
  bool any_unseparated = false, any_skipped = false;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const bool sep = !(separated.is_array() && i < separated.size() && separated[i].is_boolean()) ||
                     separated[i].get<bool>() || i + 1 == lines.size();
    any_unseparated = any_unseparated || !sep;
    for (const LevelPoint& p : lines[i].points) any_skipped = any_skipped || p.skipped;
    legend.push_back({fmt::format("{}. {} \xC2\xB7 area {}{:.2f}{}", i + 1, lines[i].name,
                                  lines[i].upper_bound ? "\xE2\x89\xA4" : "", lines[i].auc, sep ? "" : " \xE2\x89\x88"),
                      StyleFor(static_cast<int>(i)), Sample::kLineAndMarker});
  }
  legend.push_back({"shade, whisker: 95 % CI", {"#999999", "", Marker::kCircle}, Sample::kBar});
  if (any_skipped) legend.push_back({"\xE2\x97\x8B hollow, dotted: skipped", CeilingStyle(), Sample::kText});
  if (any_unseparated) legend.push_back({"\xE2\x89\x88 not separated from next", CeilingStyle(), Sample::kText});
  if (std::isfinite(max_steps)) legend.push_back({fmt::format("max_steps = {}", max_steps), CeilingStyle(), Sample::kLine});
  return legend;
}

}  // namespace

Result<std::string> LadderSvg(const nlohmann::json& doc) {
  const nlohmann::json& ladder = doc.is_object() && doc.contains("ladder") ? doc["ladder"] : doc;
  if (!ladder.is_object() || !ladder.contains("levels") || !ladder["levels"].is_array() || ladder["levels"].empty()) {
    return std::unexpected(BadInput("no ladder with a non-empty \"levels\" array"));
  }
  std::vector<std::string> levels;
  for (const auto& v : ladder["levels"]) {
    if (!v.is_number()) return std::unexpected(BadInput("a level is not a number: " + v.dump()));
    levels.push_back(LevelText(v));
  }
  if (!ladder.contains("candidates") || !ladder["candidates"].is_array()) {
    return std::unexpected(BadInput("no \"candidates\" array"));
  }
  std::vector<CandidateLine> lines;
  for (const auto& c : ladder["candidates"]) {
    RA_ASSIGN_OR_RETURN(auto line, ReadCandidate(c, levels));
    lines.push_back(std::move(line));
  }
  const std::string axis = StringOr(ladder, "axis", "level");
  const double max_steps = NumberOr(ObjectOr(ObjectOr(doc, "config"), "env"), "max_steps");

  Extent y;
  y.Add(0);
  y.Add(max_steps);
  for (const CandidateLine& c : lines) {
    for (const LevelPoint& p : c.points) y.Add(p.mean), y.Add(p.hi);
  }
  const std::string subtitle = fmt::format(
      "{} candidates \xC2\xB7 {} levels of {} \xC2\xB7 lines: mean steps, shade: 95 % CI \xC2\xB7 area: mean "
      "normalised steps",
      lines.size(), levels.size(), axis);
  SvgWriter svg(kWidth, kHeight, "Ladder: mean steps before leaving the lane per level", subtitle);
  DrawTitle(svg, "Mean steps before leaving the lane, per ladder level", subtitle);
  Layout l;
  const Rect area{80, 60, 460, 370};
  l.axes = MakeAxes(area, Extent{0, 1, true}, y, 2, 6);
  l.slot = area.w / static_cast<double>(levels.size());
  l.spread = lines.size() > 1 ? std::min(7.0, l.slot * 0.5 / static_cast<double>(lines.size())) : 0;
  DrawYAxis(svg, l.axes, "steps before leaving the lane");
  DrawLevelAxis(svg, l, levels, axis);
  if (std::isfinite(max_steps)) {
    const SeriesStyle c = CeilingStyle();
    svg.Open("g", {{"class", "guide ceiling"}});
    svg.Empty("line", {{"x1", Num(area.x)}, {"x2", Num(area.right())}, {"y1", Num(l.axes.y(max_steps))},
                       {"y2", Num(l.axes.y(max_steps))}, {"stroke", c.color}, {"stroke-dasharray", c.dash}});
    svg.Close();
  }
  if (lines.empty()) DrawNote(svg, area, "no candidates in this ladder");
  // Worst first, so the best candidate's line is drawn on top.
  for (std::size_t i = lines.size(); i-- > 0;) {
    DrawCandidate(svg, l, lines[i], i, lines.size(), levels, StyleFor(static_cast<int>(i)));
  }
  const nlohmann::json separated = ladder.contains("separated_from_next") ? ladder["separated_from_next"] : nlohmann::json();
  DrawLegend(svg, Rect{area.right() + 14, area.y, kWidth - area.right() - 22, 370}, Legend(lines, separated, max_steps));
  return svg.Finish();
}

}  // namespace ra::plots
