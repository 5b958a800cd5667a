// The set of tracks a run uses, as JSON: {"seed": s₀, "count": N} names tracks s₀ … s₀+N−1
// (Track::Generate). One reader and one writer for every config that names its tracks
// (rankings, gates, tunes, and the train and mpc jobs), so the keys and their errors are
// the same everywhere; each kind checks its own cap on the count.
#pragma once

#include <cstdint>
#include <string>

#include <nlohmann/json.hpp>

#include "common/config_fields.h"
#include "common/error.h"
#include "common/json_reader.h"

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

// The `"tracks"` field of a config table whose struct keeps the set as two members (a
// ranking's seed0 and tracks, a study's), read with ReadTracks; `range_text` says the
// kind's own bounds on the count.
template <class C>
config::Field<C> TracksField(std::uint64_t C::*seed0, int C::*count, const std::string& range_text,
                             std::string doc) {
  auto f = config::MakeField<C>("tracks", config::FieldType::kObject, "", {}, std::move(doc));
  f.range_text = "object: Tracks; " + range_text;
  f.schema = {{"$ref", "#/components/schemas/Tracks"}};
  f.get = [seed0, count](const C& c) { return TracksJson(c.*seed0, c.*count); };
  f.read = [seed0, count](C& c, JsonReader& r) -> Status {
    const nlohmann::json* v = r.Child("tracks");
    return v ? ReadTracks(*v, c.*seed0, c.*count) : Status{};
  };
  return f;
}

}  // namespace ra::sim
