#include "dqn/mlp.h"

#include <algorithm>
#include <cmath>
#include <span>
#include <vector>

#include <gtest/gtest.h>

#include "dqn/adam.h"
#include "dqn/learner.h"

namespace ra::dqn {
namespace {

// Reference forward pass in double over the same (float) weights, with the parameter
// vector given explicitly so it can be perturbed in double precision.
std::vector<double> ForwardDouble(const Mlp& net, const std::vector<double>& p,
                                  const std::vector<double>& x, int batch) {
  std::vector<double> a = x;  // n_0 × batch, column-major
  for (int l = 0; l < net.NumLayers(); ++l) {
    const int in = net.sizes()[static_cast<std::size_t>(l)];
    const int out = net.sizes()[static_cast<std::size_t>(l) + 1];
    const std::size_t w0 = net.WeightOffset(l);
    const std::size_t b0 = w0 + static_cast<std::size_t>(out * in);
    std::vector<double> z(static_cast<std::size_t>(out * batch));
    for (int j = 0; j < batch; ++j) {
      for (int r = 0; r < out; ++r) {
        double s = p[b0 + static_cast<std::size_t>(r)];
        for (int c = 0; c < in; ++c) {
          s += p[w0 + static_cast<std::size_t>(c * out + r)] * a[static_cast<std::size_t>(j * in + c)];
        }
        if (l + 1 < net.NumLayers()) s = std::max(s, 0.0);
        z[static_cast<std::size_t>(j * out + r)] = s;
      }
    }
    a = std::move(z);
  }
  return a;
}

TEST(Mlp, LayoutAndCounts) {
  Mlp net({10, 64, 64, 3});
  EXPECT_EQ(net.ParamCount(), 10u * 64 + 64 + 64 * 64 + 64 + 64 * 3 + 3);
  EXPECT_EQ(net.NumLayers(), 3);
  EXPECT_EQ(net.WeightOffset(1), 10u * 64 + 64);
}

TEST(Mlp, ForwardOneMatchesBatchForwardAndReference) {
  Mlp net({4, 6, 5, 3});
  Rng rng(7);
  net.InitUniform(rng);
  BatchWorkspace ws;
  ws.Resize(net, 3);
  std::vector<double> x(12);
  for (int i = 0; i < 12; ++i) {
    x[static_cast<std::size_t>(i)] = rng.Uniform(-1, 1);
    ws.input().data()[i] = static_cast<float>(x[static_cast<std::size_t>(i)]);
  }
  for (double& v : x) v = static_cast<double>(static_cast<float>(v));
  Forward(net, ws);
  std::vector<double> p(net.params().begin(), net.params().end());
  const std::vector<double> ref = ForwardDouble(net, p, x, 3);
  ActWorkspace aws;
  for (int j = 0; j < 3; ++j) {
    std::vector<float> col(ws.input().col(j), ws.input().col(j) + 4);
    const std::span<const float> q = ForwardOne(net, col, aws);
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(q[static_cast<std::size_t>(k)], ws.output()(k, j), 1e-5);
      EXPECT_NEAR(q[static_cast<std::size_t>(k)], ref[static_cast<std::size_t>(j * 3 + k)], 1e-5);
    }
  }
}

// Backprop against central finite differences of a double-precision forward pass over
// the same weights: L = Σ c ⊙ Q with fixed random c, so ∂L/∂Q = c.
TEST(Mlp, BackwardMatchesCentralFiniteDifferences) {
  Mlp net({5, 7, 6, 3});
  Rng rng(11);
  net.InitUniform(rng);
  constexpr int kBatch = 4;
  BatchWorkspace ws;
  ws.Resize(net, kBatch);
  std::vector<double> x(5 * kBatch);
  for (std::size_t i = 0; i < x.size(); ++i) {
    const auto f = static_cast<float>(rng.Uniform(-1.5, 1.5));
    ws.input().data()[i] = f;
    x[i] = f;
  }
  std::vector<double> c(3 * kBatch);
  for (std::size_t i = 0; i < c.size(); ++i) {
    c[i] = rng.Uniform(-1, 1);
    ws.grad.back().data()[i] = static_cast<float>(c[i]);
  }
  Forward(net, ws);
  std::vector<float> grad(net.ParamCount());
  Backward(net, ws, grad);

  std::vector<double> p(net.params().begin(), net.params().end());
  auto loss = [&](const std::vector<double>& params) {
    const std::vector<double> q = ForwardDouble(net, params, x, kBatch);
    double s = 0;
    for (std::size_t i = 0; i < q.size(); ++i) s += c[i] * q[i];
    return s;
  };
  constexpr double kH = 1e-5;
  int checked = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    std::vector<double> plus = p, minus = p;
    plus[i] += kH;
    minus[i] -= kH;
    const double fd = (loss(plus) - loss(minus)) / (2 * kH);
    const double g = grad[i];
    const double scale = std::max({std::abs(fd), std::abs(g), 1e-2});
    EXPECT_LE(std::abs(fd - g) / scale, 1e-3) << "parameter " << i << ": backprop " << g
                                              << ", finite difference " << fd;
    ++checked;
  }
  EXPECT_EQ(checked, static_cast<int>(net.ParamCount()));
}

TEST(Adam, TwoStepsMatchHandComputedValues) {
  std::vector<float> p = {1.0f, -2.0f};
  Adam adam(2, AdamConfig{.lr = 0.1f, .beta1 = 0.9f, .beta2 = 0.999f, .eps = 1e-8f});
  // Step 1: m̂ = g and v̂ = g², so each parameter moves by lr·sign(g) (up to ε).
  const std::vector<float> g1 = {0.5f, -0.1f};
  adam.Step(p, g1);
  EXPECT_NEAR(p[0], 0.9f, 1e-6);
  EXPECT_NEAR(p[1], -1.9f, 1e-6);
  // Step 2 by the formula, in double: m = 0.9 m + 0.1 g, v = 0.999 v + 0.001 g².
  const std::vector<float> g2 = {-0.2f, 0.3f};
  const double expected[2] = {
      0.9 - 0.1 / (1 - 0.81) * (0.9 * 0.05 + 0.1 * -0.2) /
                (std::sqrt((0.999 * 0.00025 + 0.001 * 0.04) / (1 - 0.999 * 0.999)) + 1e-8),
      -1.9 - 0.1 / (1 - 0.81) * (0.9 * -0.01 + 0.1 * 0.3) /
                 (std::sqrt((0.999 * 0.00001 + 0.001 * 0.09) / (1 - 0.999 * 0.999)) + 1e-8)};
  adam.Step(p, g2);
  EXPECT_NEAR(p[0], expected[0], 1e-5);
  EXPECT_NEAR(p[1], expected[1], 1e-5);
  EXPECT_EQ(adam.steps(), 2);
}

TEST(Adam, ClipGradNormScalesOnlyAboveTheLimit) {
  std::vector<float> g = {3.0f, 4.0f};
  EXPECT_FLOAT_EQ(ClipGradNorm(g, 10.0f), 5.0f);
  EXPECT_FLOAT_EQ(g[0], 3.0f);
  EXPECT_FLOAT_EQ(ClipGradNorm(g, 1.0f), 5.0f);
  EXPECT_NEAR(std::hypot(g[0], g[1]), 1.0, 1e-5);
  EXPECT_NEAR(g[0] / g[1], 0.75, 1e-6);
}

TEST(Huber, ValueAndGradient) {
  EXPECT_FLOAT_EQ(Huber(0.5f, 1.0f), 0.125f);
  EXPECT_FLOAT_EQ(Huber(-3.0f, 1.0f), 2.5f);
  EXPECT_FLOAT_EQ(HuberGrad(0.5f, 1.0f), 0.5f);
  EXPECT_FLOAT_EQ(HuberGrad(-3.0f, 1.0f), -1.0f);
}

TEST(Mlp, BlendIntoHardAndPolyak) {
  Mlp a({2, 3, 1}), b({2, 3, 1});
  Rng rng(3);
  a.InitUniform(rng);
  b.InitUniform(rng);
  Mlp c = b;
  a.BlendInto(c, 0.25f);
  for (std::size_t i = 0; i < a.ParamCount(); ++i) {
    EXPECT_NEAR(c.params()[i], 0.25f * a.params()[i] + 0.75f * b.params()[i], 1e-6);
  }
  a.BlendInto(c, 1.0f);
  for (std::size_t i = 0; i < a.ParamCount(); ++i) EXPECT_EQ(c.params()[i], a.params()[i]);
}

}  // namespace
}  // namespace ra::dqn
