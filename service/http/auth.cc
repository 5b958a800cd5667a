#include "service/http/auth.h"

#include <cctype>

namespace ra::service {

bool ConstantTimeEquals(std::string_view a, std::string_view b) {
  // Walk the expected length in full whatever the input, folding every difference in.
  volatile unsigned char diff = static_cast<unsigned char>(a.size() != b.size());
  const std::size_t n = b.size();
  for (std::size_t i = 0; i < n; ++i) {
    const unsigned char x = i < a.size() ? static_cast<unsigned char>(a[i]) : 0;
    diff = diff | static_cast<unsigned char>(x ^ static_cast<unsigned char>(b[i]));
  }
  return diff == 0;
}

bool BearerMatches(std::string_view authorization, std::string_view token) {
  constexpr std::string_view kScheme = "bearer ";
  if (authorization.size() < kScheme.size()) return false;
  for (std::size_t i = 0; i < kScheme.size(); ++i) {
    if (std::tolower(static_cast<unsigned char>(authorization[i])) != kScheme[i]) return false;
  }
  std::string_view presented = authorization.substr(kScheme.size());
  while (!presented.empty() && presented.front() == ' ') presented.remove_prefix(1);
  while (!presented.empty() && (presented.back() == ' ' || presented.back() == '\r')) presented.remove_suffix(1);
  return ConstantTimeEquals(presented, token);
}

}  // namespace ra::service
