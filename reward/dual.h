// Forward-mode automatic differentiation scalar with a fixed number N of directional
// derivatives held inline (no heap, trivially copyable), for the MPC's exact gradients.
// Chosen over Eigen's AutoDiffScalar after measuring both (bench/bench_reward.cc,
// docs/dsl.md): same results, and no expression-template temporaries to work around.
#pragma once

#include <array>
#include <cmath>

namespace ra::reward {

template <int N>
struct Dual {
  double v;                 // value
  std::array<double, N> d;  // derivatives with respect to the N active inputs

  Dual() = default;  // uninitialised like double: evaluation frames cost nothing to set up
  Dual(double value) : v(value), d{} {}  // NOLINT: implicit, a constant has zero derivative

  // The input that is the i-th active variable: value x, derivative e_i.
  static Dual Variable(double x, int i) {
    Dual r(x);
    r.d[static_cast<std::size_t>(i)] = 1.0;
    return r;
  }
};

// value f(x.v) with derivative coef * x.d (the chain rule for a unary function).
template <int N>
inline Dual<N> Chain(double value, double coef, const Dual<N>& x) {
  Dual<N> r;
  r.v = value;
  for (int i = 0; i < N; ++i) r.d[i] = coef * x.d[i];
  return r;
}

// value with derivative ca * a.d + cb * b.d (binary chain rule).
template <int N>
inline Dual<N> Chain2(double value, double ca, const Dual<N>& a, double cb, const Dual<N>& b) {
  Dual<N> r;
  r.v = value;
  for (int i = 0; i < N; ++i) r.d[i] = ca * a.d[i] + cb * b.d[i];
  return r;
}

template <int N>
inline bool HasDerivative(const Dual<N>& x) {
  for (int i = 0; i < N; ++i) {
    if (x.d[i] != 0.0) return true;
  }
  return false;
}

template <int N>
inline Dual<N> operator-(const Dual<N>& x) { return Chain(-x.v, -1.0, x); }
template <int N>
inline Dual<N> operator+(const Dual<N>& a, const Dual<N>& b) {
  return Chain2(a.v + b.v, 1.0, a, 1.0, b);
}
template <int N>
inline Dual<N> operator-(const Dual<N>& a, const Dual<N>& b) {
  return Chain2(a.v - b.v, 1.0, a, -1.0, b);
}
template <int N>
inline Dual<N> operator*(const Dual<N>& a, const Dual<N>& b) {
  return Chain2(a.v * b.v, b.v, a, a.v, b);
}
template <int N>
inline Dual<N> operator/(const Dual<N>& a, const Dual<N>& b) {
  const double q = a.v / b.v;
  return Chain2(q, 1.0 / b.v, a, -q / b.v, b);
}

}  // namespace ra::reward
