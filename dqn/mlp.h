// A multilayer perceptron on Eigen float32 with forward and backward written by hand
// (ARCHITECTURE.md: 35 µs per batch-64 update against 550 µs with libtorch).
//
// Layer l maps a_l (n_l × B, one column per sample) to
//     z_{l+1} = W_l a_l + b_l,   a_{l+1} = ReLU(z_{l+1}) for hidden layers, z for the output.
// Backward, given g = ∂L/∂z_L of the output:
//     ∂L/∂W_l = g_l a_lᵀ,  ∂L/∂b_l = Σ_columns g_l,  g_{l−1} = (W_lᵀ g_l) ⊙ [a_l > 0].
// (a_l > 0 ⇔ z_l > 0 for ReLU, so the pre-activations need not be kept.)
//
// All parameters live in one flat float vector, layer by layer, W_l (column-major) then
// b_l: Adam, gradient clipping, target syncs and checkpoints are then loops over one
// array, and gradients share that layout.
#pragma once

#include <cstddef>
#include <span>
#include <vector>

#include "common/rng.h"
#include "dqn/float_matrix.h"

namespace ra::dqn {

class Mlp {
 public:
  Mlp() = default;
  // sizes = {inputs, hidden..., outputs}, at least two entries, all > 0. Parameters are 0.
  explicit Mlp(std::vector<int> sizes);

  // PyTorch's nn.Linear default: W and b uniform in ±1/sqrt(fan_in).
  void InitUniform(Rng& rng);

  int NumLayers() const { return static_cast<int>(sizes_.size()) - 1; }
  int InputSize() const { return sizes_.front(); }
  int OutputSize() const { return sizes_.back(); }
  const std::vector<int>& sizes() const { return sizes_; }
  std::size_t ParamCount() const { return static_cast<std::size_t>(params_.size()); }

  std::span<float> params() { return {params_.data(), ParamCount()}; }
  std::span<const float> params() const { return {params_.data(), ParamCount()}; }

  // Views of layer l's weights (n_{l+1} × n_l) and bias, in this net or in a gradient
  // buffer of the same layout.
  MapConstMatrix W(int l) const;
  MapConstVector b(int l) const;
  MapMatrix W(int l, std::span<float> flat) const;
  MapVector b(int l, std::span<float> flat) const;
  std::size_t WeightOffset(int l) const { return offsets_[static_cast<std::size_t>(l)]; }

  // target <- tau·this + (1 − tau)·target (tau = 1: exact copy). Same sizes required.
  void BlendInto(Mlp& target, float tau) const;

  bool SameShape(const Mlp& other) const { return sizes_ == other.sizes_; }

 private:
  std::vector<int> sizes_;
  std::vector<std::size_t> offsets_;  // start of W_l in params_; b_l follows it
  FloatVec params_;
};

// Preallocated buffers of a batch forward/backward pass: after Resize(), Forward and
// Backward allocate nothing.
struct BatchWorkspace {
  int batch = 0;
  std::vector<FloatMatrix> act;   // act[0] = input (n_0 × B), act[l+1] = output of layer l
  std::vector<FloatMatrix> grad;  // grad[l] = ∂L/∂z of layer l's output (n_{l+1} × B)

  void Resize(const Mlp& net, int batch_size);
  FloatMatrix& input() { return act.front(); }
  const FloatMatrix& output() const { return act.back(); }
};

// Forward over the columns of ws.input(); result in ws.output().
void Forward(const Mlp& net, BatchWorkspace& ws);

// Backward from ws.grad.back() (= ∂L/∂output, set by the caller) after Forward on the
// same workspace; writes the parameter gradient into `grad` (ParamCount() floats).
void Backward(const Mlp& net, BatchWorkspace& ws, std::span<float> grad);

// Buffers of a one-sample forward pass (acting).
struct ActWorkspace {
  std::vector<FloatVec> act;
  void Resize(const Mlp& net);
};

// Outputs of one input (InputSize() floats); the returned view lives in `ws`.
std::span<const float> ForwardOne(const Mlp& net, std::span<const float> input, ActWorkspace& ws);

// Index of the largest entry; the first one on ties (so the choice is deterministic).
int ArgMax(const float* values, int n);

}  // namespace ra::dqn
