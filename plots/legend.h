// The legend: one row per series with its line sample (colour + dash) and marker, so an
// entry is identifiable without colour.
#pragma once

#include <string>
#include <vector>

#include "plots/scale.h"
#include "plots/series_style.h"
#include "plots/svg_writer.h"

namespace ra::plots {

enum class Sample {
  kLine,           // a line in the series' colour and dash
  kMarker,         // the series' marker
  kLineAndMarker,  // both
  kBar,            // a filled box (bar series)
  kText,           // no sample: the label explains a symbol drawn in the plot
};

struct LegendEntry {
  std::string label;  // user text allowed (escaped by the writer, shortened to fit)
  SeriesStyle style;
  Sample sample;
  bool hollow = false;  // the marker sample drawn hollow (a second family of lines)
};

// Stacks the entries top-down in `box` (rows of 18 px); entries that do not fit are
// summarised as "+N more". Labels are cut to fit the box's width.
void DrawLegend(SvgWriter& svg, const Rect& box, const std::vector<LegendEntry>& entries);

}  // namespace ra::plots
