// The ranking chart (paper Fig. 10): mean steps before leaving the lane per candidate,
// best first, with 95 % confidence whiskers; the reference policies (hold, pure
// pursuit) as horizontal lines, the MPC reference where the report has one, and the
// episode length cap as a dotted ceiling.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "common/error.h"

namespace ra::plots {

// `report` is mcts::ToJson(RankReport): {"ranking":[{name, rank, mean_steps, ci95,
// success_rate, separated_from_next, mpc?}], "references":[{name, mean_steps}],
// "config":{env:{max_steps}, tracks:{seed, count}}, "mpc"?}. The MPC reference is read
// from the report's "mpc" (a line) and from each row's "mpc" (a marker over that bar),
// as a number of steps or an object with "mean_steps", "steps_in_lane" or "steps".
// Fails with kInvalidArgument "bad_plot_input" when "ranking" is not an array.
Result<std::string> RankingSvg(const nlohmann::json& report);

}  // namespace ra::plots
