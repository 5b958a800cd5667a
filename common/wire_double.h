// Doubles on the wire between processes (task specs and results): JSON numbers in the
// shortest text that reads back to the same double, and the values JSON has no number
// for (inf, nan) as strings, so a result merged from tasks equals the one computed here.
#pragma once

#include <cmath>
#include <string>

#include <nlohmann/json.hpp>

#include "common/error.h"

namespace ra {

inline nlohmann::json WireDouble(double x) {
  if (std::isfinite(x)) return x;
  if (std::isnan(x)) return "nan";
  return x > 0 ? "inf" : "-inf";
}

// `code` names the error a malformed value gives ("bad_episode_record").
inline Result<double> ReadWireDouble(const nlohmann::json& j, const std::string& field, const std::string& code) {
  if (j.is_number()) return j.get<double>();
  if (j.is_string()) {
    const std::string s = j.get<std::string>();
    if (s == "nan") return std::nan("");
    if (s == "inf") return HUGE_VAL;
    if (s == "-inf") return -HUGE_VAL;
  }
  return MakeError(ErrorKind::kInvalidArgument, code, field + " is not a number");
}

}  // namespace ra
