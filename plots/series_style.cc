#include "plots/series_style.h"

#include <array>
#include <cmath>
#include <numbers>

namespace ra::plots {
namespace {

// Okabe–Ito, without yellow (too light on white) and black (kept for references).
constexpr std::array<const char*, 6> kColors = {"#0072B2", "#D55E00", "#009E73",
                                                "#CC79A7", "#56B4E9", "#E69F00"};
constexpr std::array<const char*, 5> kDashes = {"", "6 3", "2 3", "8 3 2 3", "12 4"};
constexpr std::array<Marker, 8> kMarkers = {Marker::kCircle,   Marker::kSquare,       Marker::kTriangle,
                                            Marker::kDiamond,  Marker::kCross,        Marker::kTriangleDown,
                                            Marker::kPlus,     Marker::kStar};

std::string Polygon(const std::vector<std::pair<double, double>>& pts) {
  std::string s;
  for (const auto& [x, y] : pts) s += Num(x) + "," + Num(y) + " ";
  if (!s.empty()) s.pop_back();
  return s;
}

}  // namespace

SeriesStyle StyleFor(int index) {
  const auto i = static_cast<std::size_t>(index < 0 ? 0 : index);
  return {kColors[i % kColors.size()], kDashes[i % kDashes.size()], kMarkers[i % kMarkers.size()]};
}

SeriesStyle HoldStyle() { return {"#444444", "4 4", Marker::kSquare}; }
SeriesStyle PurePursuitStyle() { return {"#000000", "10 4 2 4", Marker::kTriangle}; }
SeriesStyle MpcStyle() { return {"#7a3e9d", "", Marker::kStar}; }
SeriesStyle CeilingStyle() { return {"#999999", "1 3", Marker::kPlus}; }

void DrawMarker(SvgWriter& svg, Marker marker, double x, double y, double size,
                const std::string& color, bool filled) {
  const double r = size / 2;
  const std::string fill = filled ? color : "#ffffff";
  const Attrs paint = {{"fill", fill}, {"stroke", color}, {"stroke-width", "1.5"}};
  auto with = [&](Attrs a) {
    a.insert(a.end(), paint.begin(), paint.end());
    return a;
  };
  switch (marker) {
    case Marker::kCircle:
      svg.Empty("circle", with({{"cx", Num(x)}, {"cy", Num(y)}, {"r", Num(r)}}));
      break;
    case Marker::kSquare:
      svg.Empty("rect", with({{"x", Num(x - r * 0.85)}, {"y", Num(y - r * 0.85)},
                              {"width", Num(1.7 * r)}, {"height", Num(1.7 * r)}}));
      break;
    case Marker::kTriangle:
      svg.Empty("polygon", with({{"points", Polygon({{x, y - r}, {x + r, y + r * 0.8}, {x - r, y + r * 0.8}})}}));
      break;
    case Marker::kTriangleDown:
      svg.Empty("polygon", with({{"points", Polygon({{x, y + r}, {x + r, y - r * 0.8}, {x - r, y - r * 0.8}})}}));
      break;
    case Marker::kDiamond:
      svg.Empty("polygon", with({{"points", Polygon({{x, y - r}, {x + r, y}, {x, y + r}, {x - r, y}})}}));
      break;
    case Marker::kCross:
    case Marker::kPlus: {
      PathData p;
      const double k = marker == Marker::kCross ? r * 0.8 : r;
      if (marker == Marker::kCross) {
        p.MoveTo(x - k, y - k), p.LineTo(x + k, y + k), p.MoveTo(x - k, y + k), p.LineTo(x + k, y - k);
      } else {
        p.MoveTo(x - k, y), p.LineTo(x + k, y), p.MoveTo(x, y - k), p.LineTo(x, y + k);
      }
      svg.Empty("path", {{"d", p.str()}, {"fill", "none"}, {"stroke", color}, {"stroke-width", "2"}});
      break;
    }
    case Marker::kStar: {
      std::vector<std::pair<double, double>> pts;
      for (int k = 0; k < 10; ++k) {
        const double a = -std::numbers::pi / 2 + k * std::numbers::pi / 5;
        const double rr = k % 2 == 0 ? r * 1.15 : r * 0.5;
        pts.emplace_back(x + rr * std::cos(a), y + rr * std::sin(a));
      }
      svg.Empty("polygon", with({{"points", Polygon(pts)}}));
      break;
    }
  }
}

}  // namespace ra::plots
