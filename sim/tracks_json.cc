#include "sim/tracks_json.h"

#include "common/json_reader.h"

namespace ra::sim {

Status ReadTracks(const nlohmann::json& j, std::uint64_t& seed0, int& count) {
  JsonReader t(j, "tracks");
  RA_TRY(t.Unsigned("seed", seed0));
  RA_TRY(t.Integer("count", count));
  return t.RejectUnknown();
}

nlohmann::json TracksJson(std::uint64_t seed0, int count) { return {{"seed", seed0}, {"count", count}}; }

}  // namespace ra::sim
