// A labelled scatter plot (one marker per item, its name beside it) with an optional
// y = x diagonal: the predictive-validity study draws predicted rank against trained rank
// (docs/learnability.md), where agreement puts every point on the diagonal.
#pragma once

#include <string>
#include <vector>

#include "common/error.h"

namespace ra::plots {

struct ScatterPoint {
  std::string label;
  double x = 0, y = 0;
};

struct ScatterChart {
  std::string title, subtitle;
  std::string x_label, y_label;  // with units or "(1 = best)"
  std::vector<ScatterPoint> points;
  bool diagonal = false;         // draw y = x
};

// kInvalidArgument for no points or a non-finite coordinate.
Result<std::string> ScatterSvg(const ScatterChart& chart);

}  // namespace ra::plots
