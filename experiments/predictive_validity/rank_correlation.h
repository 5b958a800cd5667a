// Rank agreement of a predictor with the trained agents' scores over a set of rewards:
// Kendall's τ-b and Spearman's ρ, each with a percentile-bootstrap 95 % interval that
// resamples rewards (the unit the study generalises over; docs/learnability.md, "The
// predictive-validity study"). A reward drawn twice ties with itself on both sides, which
// τ-b's tie correction and ρ's mean ranks absorb.
#pragma once

#include <cstdint>
#include <vector>

namespace ra::experiments {

struct RankAgreement {
  double tau = 0, tau_lo = 0, tau_hi = 0;  // NaN when either side is constant
  double rho = 0, rho_lo = 0, rho_hi = 0;
  int defined = 0;                         // resamples where τ was defined
};

// `predicted` and `trained` are per reward, higher = better on both sides.
RankAgreement AgreeOverRewards(const std::vector<double>& predicted, const std::vector<double>& trained,
                               int resamples, std::uint64_t seed);

}  // namespace ra::experiments
