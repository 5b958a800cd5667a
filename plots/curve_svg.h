// The learning curve of a training run (paper Fig. 2): episode steps (top panel) and
// episode return (bottom panel) over training steps, each as the raw per-episode points
// and a trailing moving average.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "common/error.h"

namespace ra::plots {

struct CurveEpisode {
  double step = 0;   // environment step at which the episode ended
  double steps = 0;  // episode length before leaving the lane, steps
  double ret = 0;    // undiscounted return
};

struct LearningCurveData {
  std::string title;                  // e.g. the reward's name (user text)
  std::vector<CurveEpisode> episodes; // in step order
};

// Trailing moving average with a window of `window` values (shorter at the start).
std::vector<double> MovingAverage(const std::vector<double>& values, int window);
// The window used for n episodes: n/20 clamped to [1, 100].
int SmoothingWindow(std::size_t episodes);

// From dqn::ToJson(LearningCurve) ({"episodes":[{step, steps, return}], …}), or an
// object holding it under "curve" / "learning_curve". kInvalidArgument
// "bad_plot_input" when no episode array is found.
Result<LearningCurveData> CurveFromJson(const nlohmann::json& doc);

std::string CurveSvg(const LearningCurveData& curve);

}  // namespace ra::plots
