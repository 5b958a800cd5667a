// The difficulty-ladder chart: mean steps before leaving the lane against the ladder's
// levels, one line per candidate (own dash and marker) inside its 95 % CI band. Levels
// are equally spaced (they are a sweep, not a continuous axis: 5, 10, 20, 50, 200
// iterations read better evenly), labelled with their values and the axis name. A level
// a candidate skipped after clearly failing an easier one is a hollow marker on a
// dotted line, at the steps the area metric carries forward for it.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "common/error.h"

namespace ra::plots {

// `doc` is mcts::ToJson(RankReport) with a "ladder" object, or that object itself:
// {axis, levels:[L...], candidates:[{name, auc, auc_ci95, auc_is_upper_bound,
// hardest_passed, stopped_after, levels:[{level, mean_steps, ci95, success_rate, …} |
// {level, skipped:true}]}], order, separated_from_next}. env.max_steps is read from the
// report's "config" when present (a dotted ceiling).
// Fails with kInvalidArgument "bad_plot_input" when there is no ladder, its "levels" is
// not a non-empty array of numbers, "candidates" is not an array of objects, or a
// candidate's "levels" does not have one entry per ladder level.
Result<std::string> LadderSvg(const nlohmann::json& doc);

}  // namespace ra::plots
