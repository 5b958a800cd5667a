// Line charts over categorical levels — a sweep such as 10, 30, 50 m/s or 5 … 200 search
// iterations, equally spaced as LadderSvg spaces them — in one or more panels side by side
// that share the y axis. Each line has a mean per level with an optional 95 % CI band and
// whisker, its own colour, dash and marker (filled or hollow), so two families of lines
// (e.g. MCTS and DQN for the same rewards) read apart without colour. Plain structs in,
// SVG out; the experiment reports build these from their results.json.
#pragma once

#include <string>
#include <vector>

#include "common/error.h"
#include "plots/json_access.h"
#include "plots/legend.h"
#include "plots/series_style.h"

namespace ra::plots {

struct LevelLine {
  std::string name;        // tooltip text
  SeriesStyle style;
  bool hollow = false;     // hollow markers
  std::vector<double> mean;    // per level of the panel; NaN = not measured (line breaks)
  std::vector<double> lo, hi;  // per level, or empty: no band
};

struct LevelPanel {
  std::string title;                // above the panel
  std::string x_title;              // below the level labels
  std::vector<std::string> levels;  // x labels, left to right
  std::vector<LevelLine> lines;
};

struct LevelChart {
  std::string title, subtitle;
  std::string y_title = "steps before leaving the lane";
  double ceiling = kAbsent;  // a dotted guide (max_steps), drawn when finite
  std::vector<LevelPanel> panels;
  std::vector<LegendEntry> legend;  // drawn on the right, as given
};

// Fails with kInvalidArgument "bad_plot_input" when there is no panel, a panel has no
// levels, or a line's mean (or a non-empty lo / hi) does not have one value per level.
Result<std::string> LevelChartSvg(const LevelChart& chart);

}  // namespace ra::plots
