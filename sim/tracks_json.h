// The set of tracks a run uses, as JSON: {"seed": s₀, "count": N} names tracks s₀ … s₀+N−1
// (Track::Generate). One reader and one writer for every config that names its tracks
// (rankings, and the train and mpc jobs), so the keys and their errors are the same
// everywhere.
#pragma once

#include <cstdint>

#include <nlohmann/json.hpp>

#include "common/error.h"

namespace ra::sim {

// Reads the keys present into seed0 and count (absent keys keep the value passed in);
// other keys are an error. Errors name "tracks.<key>".
Status ReadTracks(const nlohmann::json& j, std::uint64_t& seed0, int& count);

nlohmann::json TracksJson(std::uint64_t seed0, int count);

}  // namespace ra::sim
