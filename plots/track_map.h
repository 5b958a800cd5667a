// Drawing a stretch of the track on map axes: the lane (filled), its edges at
// centerline ± w along the normal, and the dashed centerline. Shared by the
// trajectories and MPC plots.
#pragma once

#include <vector>

#include "plots/axes.h"
#include "plots/svg_writer.h"
#include "sim/track.h"

namespace ra::plots {

struct PathPoint {
  double x = 0;  // m
  double y = 0;  // m
};

// Arc length reached by the points (max over their projections), m.
double ReachedArcLength(const sim::Track& track, const std::vector<PathPoint>& points);

// Extent of the track's lane between arc lengths [0, s_end] (edges included).
void AddTrackExtent(const sim::Track& track, double lane_half_width, double s_end, Extent& x, Extent& y);

// The lane between [0, s_end] on `axes`.
void DrawTrack(SvgWriter& svg, const Axes& axes, const sim::Track& track, double lane_half_width, double s_end);

// |d| of each point relative to the track (projection from the previous point's index).
std::vector<double> LateralOffsets(const sim::Track& track, const std::vector<PathPoint>& points);

}  // namespace ra::plots
