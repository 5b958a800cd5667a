#include "experiments/predictive_validity/rank_correlation.h"

#include <cmath>
#include <limits>

#include "common/rng.h"
#include "common/stats.h"
#include "experiments/distance_regret/correlation.h"
#include "experiments/ranking_agreement/kendall.h"

namespace ra::experiments {
namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

bool Constant(const std::vector<double>& x) {
  for (double v : x) {
    if (v != x.front()) return false;
  }
  return true;
}

// Spearman's ρ, NaN (not correlation.h's 0) when a side is constant: an undefined order
// must not read as "no agreement".
double Rho(const std::vector<double>& x, const std::vector<double>& y) {
  if (x.size() < 2 || Constant(x) || Constant(y)) return kNan;
  return Spearman(x, y);
}

}  // namespace

RankAgreement AgreeOverRewards(const std::vector<double>& predicted, const std::vector<double>& trained,
                               int resamples, std::uint64_t seed) {
  RankAgreement out;
  out.tau = Kendall(predicted, trained).tau_b;
  out.rho = Rho(predicted, trained);
  const std::size_t n = predicted.size();
  Rng rng(seed);
  std::vector<double> taus, rhos, x(n), y(n);
  for (int b = 0; b < resamples; ++b) {
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t k = rng.Below(static_cast<std::uint32_t>(n));
      x[i] = predicted[k];
      y[i] = trained[k];
    }
    const double tau = Kendall(x, y).tau_b, rho = Rho(x, y);
    if (std::isfinite(tau)) taus.push_back(tau);
    if (std::isfinite(rho)) rhos.push_back(rho);
  }
  out.defined = static_cast<int>(taus.size());
  out.tau_lo = taus.empty() ? kNan : Percentile(taus, 0.025);
  out.tau_hi = taus.empty() ? kNan : Percentile(taus, 0.975);
  out.rho_lo = rhos.empty() ? kNan : Percentile(rhos, 0.025);
  out.rho_hi = rhos.empty() ? kNan : Percentile(rhos, 0.975);
  return out;
}

}  // namespace ra::experiments
