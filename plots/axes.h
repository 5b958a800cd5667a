// Cartesian axes: a plot area, its scales and ticks, and how they are drawn (frame,
// grid, tick marks, tick labels, axis titles with units).
#pragma once

#include <string>
#include <string_view>

#include "plots/scale.h"
#include "plots/svg_writer.h"

namespace ra::plots {

struct Axes {
  Rect area;      // the plot area, px
  Ticks xt, yt;   // ticks (their lo/hi are the scales' domains)
  LinearScale x;  // data x → px
  LinearScale y;  // data y → px (upwards)
};

// Nice-tick axes covering the extents.
Axes MakeAxes(const Rect& area, const Extent& x, const Extent& y, int x_ticks = 8, int y_ticks = 6);

// Axes with one data unit the same length in x and y (maps of the track): the smaller
// span is widened around its centre.
Axes MakeEqualAxes(const Rect& area, const Extent& x, const Extent& y);

// Frame, light grid, ticks and labels; `x_label`/`y_label` carry the unit ("x (m)").
void DrawAxes(SvgWriter& svg, const Axes& axes, std::string_view x_label, std::string_view y_label);
// Only the y side (for category x axes).
void DrawYAxis(SvgWriter& svg, const Axes& axes, std::string_view y_label);

// A dashed horizontal line across the plot area at data y (references), with `label` at
// its right end (a series named `series`, or a plain guide when that is empty); returns false when y is outside the axes (nothing drawn).
bool DrawHorizontalLine(SvgWriter& svg, const Axes& axes, double y, const std::string& color,
                        const std::string& dash, std::string_view series, std::string_view label);

// Title (bold) and an optional subtitle at the top left.
void DrawTitle(SvgWriter& svg, std::string_view title, std::string_view subtitle = "");

// <clipPath id=…> with the area's rectangle; use "url(#id)" as clip-path.
void DefineClip(SvgWriter& svg, std::string_view id, const Rect& area);

// A short note (e.g. "no data") centred in the area.
void DrawNote(SvgWriter& svg, const Rect& area, std::string_view text);

}  // namespace ra::plots
