// ASCII lower-casing for protocol tokens (header names, schemes, hosts), which HTTP and
// URLs compare case-insensitively; locale-independent on purpose.
#pragma once

#include <algorithm>
#include <cctype>
#include <string>
#include <string_view>

namespace ra::service {

inline std::string AsciiLower(std::string_view s) {
  std::string out(s);
  std::transform(out.begin(), out.end(), out.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return out;
}

}  // namespace ra::service
