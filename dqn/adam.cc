#include "dqn/adam.h"

#include <cmath>

#include "common/check.h"

namespace ra::dqn {

Adam::Adam(std::size_t params, const AdamConfig& config)
    : config_(config), m_(params, 0.0f), v_(params, 0.0f) {}

void Adam::Step(std::span<float> params, std::span<const float> grad) {
  RA_CHECK_EQ(params.size(), static_cast<std::size_t>(m_.size()));
  RA_CHECK_EQ(grad.size(), params.size());
  ++t_;
  const auto n = static_cast<Eigen::Index>(params.size());
  MapVector p(params.data(), n);
  MapConstVector g(grad.data(), n);
  // Bias corrections in double: 1 − β₂ᵗ is tiny early on and float pow loses digits.
  const double bc1 = 1.0 - std::pow(static_cast<double>(config_.beta1), static_cast<double>(t_));
  const double bc2 = 1.0 - std::pow(static_cast<double>(config_.beta2), static_cast<double>(t_));
  const auto step = static_cast<float>(config_.lr / bc1);
  const auto inv_sqrt_bc2 = static_cast<float>(1.0 / std::sqrt(bc2));
  MapVector m = Map(m_);
  MapVector v = Map(v_);
  m = config_.beta1 * m + (1.0f - config_.beta1) * g;
  v = config_.beta2 * v + (1.0f - config_.beta2) * g.cwiseProduct(g);
  p.array() -= step * m.array() / (v.array().sqrt() * inv_sqrt_bc2 + config_.eps);
}

float ClipGradNorm(std::span<float> grad, float max_norm) {
  MapVector g(grad.data(), static_cast<Eigen::Index>(grad.size()));
  const float norm = g.norm();
  if (max_norm > 0.0f && norm > max_norm) g *= max_norm / (norm + 1e-6f);
  return norm;
}

}  // namespace ra::dqn
