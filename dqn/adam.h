// Adam (Kingma & Ba 2015, Algorithm 1) over a flat parameter vector, in PyTorch's form:
//   m ← β₁m + (1−β₁)g,  v ← β₂v + (1−β₂)g²,
//   θ ← θ − (lr / (1−β₁ᵗ)) · m / (sqrt(v) / sqrt(1−β₂ᵗ) + ε).
// Plus global gradient-norm clipping (Pascanu et al. 2013), as torch.nn.utils.clip_grad_norm_.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "dqn/mlp.h"

namespace ra::dqn {

struct AdamConfig {
  float lr = 5e-4f;
  float beta1 = 0.9f;
  float beta2 = 0.999f;
  float eps = 1e-8f;
};

class Adam {
 public:
  Adam() = default;
  Adam(std::size_t params, const AdamConfig& config);

  // One update of `params` with gradient `grad` (same length as at construction).
  void Step(std::span<float> params, std::span<const float> grad);

  std::int64_t steps() const { return t_; }

 private:
  AdamConfig config_;
  FloatVec m_;
  FloatVec v_;
  std::int64_t t_ = 0;
};

// Global L2 norm of `grad`; when it exceeds max_norm > 0, scales grad by
// max_norm / (norm + 1e-6). Returns the norm before clipping.
float ClipGradNorm(std::span<float> grad, float max_norm);

}  // namespace ra::dqn
