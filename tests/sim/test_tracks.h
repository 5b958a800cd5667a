// Hand-built tracks for tests: straight lines and circles with known geometry.
#pragma once

#include <cmath>
#include <memory>
#include <vector>

#include "sim/track.h"

namespace ra::sim::testing {

inline std::shared_ptr<const Track> StraightTrack(double length, StartState start = {}) {
  std::vector<TrackPoint> pts;
  for (int i = 0; i * 0.5 <= length; ++i) pts.push_back({i * 0.5, 0.0, 0.0, 0.0});
  return std::make_shared<const Track>(Track::FromPoints(std::move(pts), 0.5, start));
}

}  // namespace ra::sim::testing
