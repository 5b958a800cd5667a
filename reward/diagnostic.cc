#include "reward/diagnostic.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>

namespace ra::reward {

std::string Quote(std::string_view text) {
  constexpr std::size_t kMaxShown = 32;
  std::string out = "'";
  const std::size_t shown = text.size() > kMaxShown ? kMaxShown : text.size();
  for (std::size_t i = 0; i < shown; ++i) {
    const auto c = static_cast<unsigned char>(text[i]);
    if (c >= 0x20 && c < 0x7F) {
      out += static_cast<char>(c);
    } else {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02X", static_cast<unsigned>(c));
      out += buf;
    }
  }
  if (shown < text.size()) out += "...";
  out += "'";
  return out;
}

}  // namespace ra::reward

namespace ra::reward {

std::string FormatNumber(double value) {
  if (value == 0) value = 0.0;  // print -0 as 0
  char buf[40];
  for (int precision = 6; precision <= 17; ++precision) {
    std::snprintf(buf, sizeof buf, "%.*g", precision, value);
    if (std::strtod(buf, nullptr) == value) break;
  }
  return buf;
}

std::string FormatShort(double value) {
  if (value == 0) value = 0.0;
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.6g", value);
  return buf;
}

namespace {

// Optimal-string-alignment distance; names are short (checked by the caller).
std::size_t EditDistance(std::string_view a, std::string_view b) {
  std::vector<std::vector<std::size_t>> dp(a.size() + 1, std::vector<std::size_t>(b.size() + 1));
  for (std::size_t i = 0; i <= a.size(); ++i) dp[i][0] = i;
  for (std::size_t j = 0; j <= b.size(); ++j) dp[0][j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t cost = a[i - 1] == b[j - 1] ? 0 : 1;
      dp[i][j] = std::min({dp[i - 1][j] + 1, dp[i][j - 1] + 1, dp[i - 1][j - 1] + cost});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1]) {
        dp[i][j] = std::min(dp[i][j], dp[i - 2][j - 2] + 1);
      }
    }
  }
  return dp[a.size()][b.size()];
}

}  // namespace

std::string ClosestName(std::string_view name, const std::vector<std::string_view>& candidates) {
  constexpr std::size_t kMaxLength = 64;  // longer names are not typos of ours
  if (name.size() > kMaxLength) return {};
  std::string_view best;
  std::size_t best_distance = 3;  // suggest only within two edits
  for (std::string_view c : candidates) {
    if (c.size() > kMaxLength) continue;
    const std::size_t dist = EditDistance(name, c);
    // A distance equal to the length would mean "replace everything": no suggestion.
    if (dist < best_distance && dist < name.size() && dist < c.size()) {
      best = c;
      best_distance = dist;
    }
  }
  return std::string(best);
}

}  // namespace ra::reward
