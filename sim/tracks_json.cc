#include "sim/tracks_json.h"

namespace ra::sim {

const config::Table<TrackSet>& TrackSetFields() {
  using C = TrackSet;
  static const config::Table<C> table = {
      config::Integer("seed", &C::seed, "", config::Ge(0), "first track seed; the tracks are seed … seed + count − 1"),
      config::Integer("count", &C::count, "tracks", config::Ge(1), "number of tracks (each job kind caps it)"),
  };
  return table;
}

Status ReadTracks(const nlohmann::json& j, std::uint64_t& seed0, int& count) {
  RA_ASSIGN_OR_RETURN(const TrackSet t, config::FromJson(TrackSetFields(), j, "tracks", TrackSet{seed0, count}));
  seed0 = t.seed;
  count = t.count;
  return {};
}

nlohmann::json TracksJson(std::uint64_t seed0, int count) {
  return config::ToJson(TrackSetFields(), TrackSet{seed0, count});
}

}  // namespace ra::sim
