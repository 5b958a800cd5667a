// Kendall's rank correlation τ-b (Kendall 1945, with the tie correction) between two
// scorings of the same items: +1 when both order every pair alike, −1 when every pair is
// reversed. NaN when one scoring is constant (the order is undefined).
#pragma once

#include <cmath>
#include <cstddef>
#include <limits>
#include <span>

namespace ra::experiments {

struct KendallTau {
  double tau_b = 0;  // (C − D) / sqrt((n0 − tx)(n0 − ty))
  int concordant = 0;
  int discordant = 0;
  int ties_x = 0;    // pairs tied in x only or in both
  int ties_y = 0;    // pairs tied in y only or in both
};

inline KendallTau Kendall(std::span<const double> x, std::span<const double> y) {
  KendallTau k;
  const std::size_t n = x.size() < y.size() ? x.size() : y.size();
  int pairs = 0;
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 1; j < n; ++j) {
      ++pairs;
      const double dx = x[i] - x[j], dy = y[i] - y[j];
      if (dx == 0) ++k.ties_x;
      if (dy == 0) ++k.ties_y;
      if (dx == 0 || dy == 0) continue;
      if ((dx > 0) == (dy > 0)) {
        ++k.concordant;
      } else {
        ++k.discordant;
      }
    }
  }
  const double denom = std::sqrt(static_cast<double>(pairs - k.ties_x) *
                                 static_cast<double>(pairs - k.ties_y));
  k.tau_b = denom > 0 ? (k.concordant - k.discordant) / denom
                      : std::numeric_limits<double>::quiet_NaN();
  return k;
}

}  // namespace ra::experiments
