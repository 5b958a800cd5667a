// The trajectories of one seed (paper Fig. 11): the track with its lane edges, every
// candidate's path over it, the MPC path when given, and the points outside the lane
// marked with a cross.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "common/error.h"
#include "plots/track_map.h"
#include "sim/episode.h"
#include "sim/track.h"

namespace ra::plots {

struct CandidatePath {
  std::string name;               // user text
  std::vector<PathPoint> points;  // centre of mass per step, m
};

struct TrajectoryPlot {
  std::uint64_t seed = 0;             // track seed (shown in the subtitle)
  double lane_half_width = 1.5;       // w, m
  std::vector<CandidatePath> paths;   // in legend order (best first)
  std::optional<CandidatePath> mpc;   // the MPC reference path, if any
};

std::string TrajectoriesSvg(const sim::Track& track, const TrajectoryPlot& plot);

// A path from an episode trace.
CandidatePath PathFromTrace(std::string name, const std::vector<sim::TraceRow>& trace);

// Paths from the service's trajectories.json artifact {"seed", "paths":[{name, x:[], y:[]}]}
// (kInvalidArgument "bad_plot_input" when "paths" is missing or x/y differ in length).
Result<std::vector<CandidatePath>> PathsFromJson(const nlohmann::json& doc);

}  // namespace ra::plots
