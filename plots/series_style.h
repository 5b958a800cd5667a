// How a series looks: colour, dash pattern and marker. The palette is Okabe–Ito
// (distinguishable with the common colour-vision deficiencies) and every series also
// differs in dash pattern and marker shape, so a plot reads without colour at all.
#pragma once

#include <string>

#include "plots/svg_writer.h"

namespace ra::plots {

enum class Marker { kCircle, kSquare, kTriangle, kDiamond, kCross, kTriangleDown, kPlus, kStar };

struct SeriesStyle {
  std::string color;  // stroke / fill, "#rrggbb"
  std::string dash;   // stroke-dasharray ("" = solid)
  Marker marker = Marker::kCircle;
};

// Style of the i-th series of a plot (colour, dash and marker cycle with periods 6, 5 and 8, so the combination repeats only after 120 series).
SeriesStyle StyleFor(int index);

// Styles reserved for reference lines (never used by StyleFor for candidates' colours
// to be confused with): hold, pure pursuit, MPC, the max_steps ceiling.
SeriesStyle HoldStyle();
SeriesStyle PurePursuitStyle();
SeriesStyle MpcStyle();
SeriesStyle CeilingStyle();

// A marker of `size` px (about the diameter) centred on (x, y).
void DrawMarker(SvgWriter& svg, Marker marker, double x, double y, double size,
                const std::string& color, bool filled = true);

}  // namespace ra::plots
