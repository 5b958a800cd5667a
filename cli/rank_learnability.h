// `rank --learnability`'s text table (docs/learnability.md); the axis itself is attached by
// learnability/rank_axis.h, which rank jobs use too.
#pragma once

#include <nlohmann/json.hpp>

namespace ra::cli {

// The text table of the learnability axis, in the predicted learner order.
void PrintLearnability(const nlohmann::json& report_json);

}  // namespace ra::cli
