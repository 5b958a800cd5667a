// A streaming (SAX) pass over a request body before it becomes a JSON value. nlohmann's
// values are destroyed and copied recursively, so a 300 000-deep body would overflow the
// stack after parsing; a number such as 1e400 makes the DOM parser throw; an integer
// ≥ 2^63 parses as unsigned and reads back as a negative int64. The guard refuses all of
// these before any value is built, naming the field they sit in.
#pragma once

#include <string_view>

#include "common/error.h"

namespace ra::service {

inline constexpr int kMaxJsonDepth = 64;  // objects and arrays nested in a request body

// kParse "invalid_json" (not JSON, or nested deeper than kMaxJsonDepth: 400) or a field
// error (a number outside the double range or an integer outside int64: 422).
Status GuardJson(std::string_view text);

}  // namespace ra::service
