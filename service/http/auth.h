// Bearer-token protection of mutating routes. The comparison takes the same time for
// every token of a given length, whatever its content.
#pragma once

#include <string_view>

namespace ra::service {

bool ConstantTimeEquals(std::string_view a, std::string_view b);

// True when `authorization` is "Bearer <token>" (scheme case-insensitive).
bool BearerMatches(std::string_view authorization, std::string_view token);

}  // namespace ra::service
