// Writing plots to files (the CLI's --svg DIR): the same renderers the service uses.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "common/error.h"
#include "plots/trajectories_svg.h"
#include "sim/track.h"

namespace ra::plots {

// Writes `svg` to `path` (kIo "write_failed" naming the path on failure).
Status WriteSvgFile(const std::string& path, const std::string& svg);

// What a ranking run can draw beyond the chart: the trajectories of one seed (when
// `track` is set) and a search tree (when `tree` is set: MctsPolicy::captured_tree() or
// any document SelectTree accepts).
struct RankPictures {
  const sim::Track* track = nullptr;  // the track of trajectories.seed
  TrajectoryPlot trajectories;
  const nlohmann::json* tree = nullptr;
  std::string tree_caption;  // "candidate · seed S" (user text)
};

// Creates `dir` if needed and writes ranking.svg (from mcts::ToJson(RankReport)),
// ladder.svg when the report has a "ladder", and, when given, trajectories.svg and
// tree.svg. Stops at the first failure.
Status WriteRankSvgs(const std::string& dir, const nlohmann::json& report, const RankPictures& pictures = {});

}  // namespace ra::plots
