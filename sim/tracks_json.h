// The set of tracks a run uses, as JSON: {"seed": s₀, "count": N} names tracks s₀ … s₀+N−1
// (Track::Generate). One reader and one writer for every config that names its tracks
// (rankings, gates, tunes, and the train and mpc jobs), so the keys and their errors are
// the same everywhere; each kind checks its own cap on the count.
#pragma once

#include <cstdint>

#include <nlohmann/json.hpp>

#include "common/config_fields.h"
#include "common/error.h"

namespace ra::sim {

struct TrackSet {
  std::uint64_t seed = 0;  // first track seed
  int count = 1;           // number of tracks
};

// The field table: the JSON keys, the docs' table and the OpenAPI `Tracks` schema. Bounds
// there are the documented floor; ReadTracks itself checks only the types.
const config::Table<TrackSet>& TrackSetFields();

// Reads the keys present into seed0 and count (absent keys keep the value passed in);
// other keys are an error. Errors name "tracks.<key>".
Status ReadTracks(const nlohmann::json& j, std::uint64_t& seed0, int& count);

nlohmann::json TracksJson(std::uint64_t seed0, int count);

}  // namespace ra::sim
