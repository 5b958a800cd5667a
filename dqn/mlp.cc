#include "dqn/mlp.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "common/check.h"

namespace ra::dqn {

Mlp::Mlp(std::vector<int> sizes) : sizes_(std::move(sizes)) {
  RA_CHECK_GE(sizes_.size(), std::size_t{2});
  std::size_t total = 0;
  for (int l = 0; l + 1 < static_cast<int>(sizes_.size()); ++l) {
    const auto in = static_cast<std::size_t>(sizes_[static_cast<std::size_t>(l)]);
    const auto out = static_cast<std::size_t>(sizes_[static_cast<std::size_t>(l) + 1]);
    RA_CHECK(in > 0 && out > 0);
    offsets_.push_back(total);
    total += out * in + out;
  }
  params_.assign(total, 0.0f);
}

void Mlp::InitUniform(Rng& rng) {
  for (int l = 0; l < NumLayers(); ++l) {
    const int in = sizes_[static_cast<std::size_t>(l)];
    const int out = sizes_[static_cast<std::size_t>(l) + 1];
    const double bound = 1.0 / std::sqrt(static_cast<double>(in));
    float* p = params_.data() + offsets_[static_cast<std::size_t>(l)];
    for (int i = 0; i < out * in + out; ++i) p[i] = static_cast<float>(rng.Uniform(-bound, bound));
  }
}

MapConstMatrix Mlp::W(int l) const {
  const auto i = static_cast<std::size_t>(l);
  return {params_.data() + offsets_[i], sizes_[i + 1], sizes_[i]};
}

MapConstVector Mlp::b(int l) const {
  const auto i = static_cast<std::size_t>(l);
  return {params_.data() + offsets_[i] + static_cast<std::size_t>(sizes_[i + 1] * sizes_[i]),
          sizes_[i + 1]};
}

MapMatrix Mlp::W(int l, std::span<float> flat) const {
  RA_CHECK_EQ(flat.size(), ParamCount());
  const auto i = static_cast<std::size_t>(l);
  return {flat.data() + offsets_[i], sizes_[i + 1], sizes_[i]};
}

MapVector Mlp::b(int l, std::span<float> flat) const {
  RA_CHECK_EQ(flat.size(), ParamCount());
  const auto i = static_cast<std::size_t>(l);
  return {flat.data() + offsets_[i] + static_cast<std::size_t>(sizes_[i + 1] * sizes_[i]),
          sizes_[i + 1]};
}

void Mlp::BlendInto(Mlp& target, float tau) const {
  RA_CHECK(SameShape(target));
  if (tau >= 1.0f) {
    target.params_ = params_;
  } else {
    MapVector t = Map(target.params_);
    t = tau * Map(params_) + (1.0f - tau) * t;
  }
}

void BatchWorkspace::Resize(const Mlp& net, int batch_size) {
  batch = batch_size;
  const int layers = net.NumLayers();
  act.resize(static_cast<std::size_t>(layers) + 1);
  grad.resize(static_cast<std::size_t>(layers));
  for (int l = 0; l <= layers; ++l) {
    act[static_cast<std::size_t>(l)].Resize(net.sizes()[static_cast<std::size_t>(l)], batch_size);
  }
  for (int l = 0; l < layers; ++l) {
    grad[static_cast<std::size_t>(l)].Resize(net.sizes()[static_cast<std::size_t>(l) + 1],
                                             batch_size);
  }
}

void Forward(const Mlp& net, BatchWorkspace& ws) {
  const int layers = net.NumLayers();
  RA_CHECK_EQ(static_cast<int>(ws.act.size()), layers + 1);
  for (int l = 0; l < layers; ++l) {
    const MapConstMatrix in = std::as_const(ws.act[static_cast<std::size_t>(l)]).map();
    MapMatrix out = ws.act[static_cast<std::size_t>(l) + 1].map();
    out.noalias() = net.W(l) * in;
    out.colwise() += net.b(l);
    if (l + 1 < layers) out = out.cwiseMax(0.0f);
  }
}

void Backward(const Mlp& net, BatchWorkspace& ws, std::span<float> grad) {
  const int layers = net.NumLayers();
  for (int l = layers - 1; l >= 0; --l) {
    const auto i = static_cast<std::size_t>(l);
    const MapConstMatrix g = std::as_const(ws.grad[i]).map();
    const MapConstMatrix a = std::as_const(ws.act[i]).map();
    net.W(l, grad).noalias() = g * a.transpose();
    net.b(l, grad) = g.rowwise().sum();
    if (l > 0) {
      MapMatrix g_prev = ws.grad[i - 1].map();
      g_prev.noalias() = net.W(l).transpose() * g;
      // ReLU derivative: pass the gradient only where the unit was active.
      g_prev = (a.array() > 0.0f).select(g_prev, 0.0f);
    }
  }
}

void ActWorkspace::Resize(const Mlp& net) {
  act.resize(net.sizes().size());
  for (std::size_t l = 0; l < act.size(); ++l) act[l].assign(static_cast<std::size_t>(net.sizes()[l]), 0.0f);
}

std::span<const float> ForwardOne(const Mlp& net, std::span<const float> input, ActWorkspace& ws) {
  RA_CHECK_EQ(static_cast<int>(input.size()), net.InputSize());
  bool fits = ws.act.size() == net.sizes().size();
  for (std::size_t l = 0; fits && l < ws.act.size(); ++l) {
    fits = ws.act[l].size() == static_cast<std::size_t>(net.sizes()[l]);
  }
  if (!fits) ws.Resize(net);
  std::copy(input.begin(), input.end(), ws.act[0].begin());
  const int layers = net.NumLayers();
  for (int l = 0; l < layers; ++l) {
    MapVector out = Map(ws.act[static_cast<std::size_t>(l) + 1]);
    out.noalias() = net.W(l) * Map(std::as_const(ws.act[static_cast<std::size_t>(l)]));
    out += net.b(l);
    if (l + 1 < layers) out = out.cwiseMax(0.0f);
  }
  return ws.act.back();
}

int ArgMax(const float* values, int n) {
  int best = 0;
  for (int i = 1; i < n; ++i) {
    if (values[i] > values[best]) best = i;
  }
  return best;
}

}  // namespace ra::dqn
