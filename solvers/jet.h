// Second-order forward-mode automatic differentiation: a Jet<N> carries a value, its
// gradient with respect to N inputs and its Hessian (packed lower triangle), all inline
// (no heap, trivially copyable). The MPC's exact Jacobians and exact Lagrangian Hessian
// come from it: every stage function of the optimal-control problem has at most a few
// inputs, so a dense N×N Hessian per stage is cheap.
//
// Propagation rules, for u = f(a) and u = f(a, b):
//   ∇u  = f' ∇a                                ∇u  = f_a ∇a + f_b ∇b
//   ∇²u = f' ∇²a + f'' ∇a ∇aᵀ                  ∇²u = f_a ∇²a + f_b ∇²b + f_aa ∇a∇aᵀ
//                                                   + f_ab (∇a∇bᵀ + ∇b∇aᵀ) + f_bb ∇b∇bᵀ
#pragma once

#include <array>
#include <cmath>
#include <cstddef>

namespace ra::solvers {

template <int N>
struct Jet {
  static constexpr int kHessianSize = N * (N + 1) / 2;
  // Packed index of Hessian entry (i, j), j <= i.
  static constexpr int H(int i, int j) { return i * (i + 1) / 2 + j; }

  double v;                             // value
  std::array<double, N> g;              // gradient
  std::array<double, kHessianSize> h;   // Hessian, packed lower triangle

  // Uninitialised like double: the reward evaluator's register frame costs nothing.
  Jet() = default;
  Jet(double value) : v(value), g{}, h{} {}  // NOLINT: a constant has zero derivatives

  // The i-th input: value x, gradient e_i, zero Hessian.
  static Jet Variable(double x, int i) {
    Jet r(x);
    r.g[static_cast<std::size_t>(i)] = 1.0;
    return r;
  }
};

inline double ValueOf(double x) { return x; }

// Found by ADL from sim/bicycle.h's templated dynamics.
template <int N>
inline double ValueOf(const Jet<N>& x) {
  return x.v;
}

// u = f(a) with f = value, f' = d1, f'' = d2 at a.v.
template <int N>
inline Jet<N> Chain(const Jet<N>& a, double value, double d1, double d2) {
  Jet<N> r;
  r.v = value;
  for (int i = 0; i < N; ++i) r.g[i] = d1 * a.g[i];
  for (int i = 0; i < N; ++i) {
    for (int j = 0; j <= i; ++j) {
      const int k = Jet<N>::H(i, j);
      r.h[k] = d1 * a.h[k] + d2 * a.g[i] * a.g[j];
    }
  }
  return r;
}

// u = f(a, b) with partials fa, fb, faa, fab, fbb at (a.v, b.v).
template <int N>
inline Jet<N> Chain2(const Jet<N>& a, const Jet<N>& b, double value, double fa, double fb,
                     double faa, double fab, double fbb) {
  Jet<N> r;
  r.v = value;
  for (int i = 0; i < N; ++i) r.g[i] = fa * a.g[i] + fb * b.g[i];
  for (int i = 0; i < N; ++i) {
    for (int j = 0; j <= i; ++j) {
      const int k = Jet<N>::H(i, j);
      r.h[k] = fa * a.h[k] + fb * b.h[k] + faa * a.g[i] * a.g[j] +
               fab * (a.g[i] * b.g[j] + b.g[i] * a.g[j]) + fbb * b.g[i] * b.g[j];
    }
  }
  return r;
}

template <int N>
inline Jet<N> operator-(const Jet<N>& a) {
  Jet<N> r;
  r.v = -a.v;
  for (int i = 0; i < N; ++i) r.g[i] = -a.g[i];
  for (int k = 0; k < Jet<N>::kHessianSize; ++k) r.h[k] = -a.h[k];
  return r;
}

template <int N>
inline Jet<N> operator+(const Jet<N>& a, const Jet<N>& b) {
  Jet<N> r;
  r.v = a.v + b.v;
  for (int i = 0; i < N; ++i) r.g[i] = a.g[i] + b.g[i];
  for (int k = 0; k < Jet<N>::kHessianSize; ++k) r.h[k] = a.h[k] + b.h[k];
  return r;
}

template <int N>
inline Jet<N> operator-(const Jet<N>& a, const Jet<N>& b) {
  Jet<N> r;
  r.v = a.v - b.v;
  for (int i = 0; i < N; ++i) r.g[i] = a.g[i] - b.g[i];
  for (int k = 0; k < Jet<N>::kHessianSize; ++k) r.h[k] = a.h[k] - b.h[k];
  return r;
}

template <int N>
inline Jet<N> operator*(const Jet<N>& a, const Jet<N>& b) {
  return Chain2(a, b, a.v * b.v, b.v, a.v, 0.0, 1.0, 0.0);
}

template <int N>
inline Jet<N> operator/(const Jet<N>& a, const Jet<N>& b) {
  const double ib = 1.0 / b.v, q = a.v * ib;
  // q = a/b: q_a = 1/b, q_b = -a/b², q_aa = 0, q_ab = -1/b², q_bb = 2a/b³.
  return Chain2(a, b, q, ib, -q * ib, 0.0, -ib * ib, 2.0 * q * ib * ib);
}

// Mixed double/Jet arithmetic (cheaper than promoting the constant).
template <int N>
inline Jet<N> operator+(const Jet<N>& a, double c) {
  Jet<N> r = a;
  r.v += c;
  return r;
}
template <int N>
inline Jet<N> operator+(double c, const Jet<N>& a) { return a + c; }
template <int N>
inline Jet<N> operator-(const Jet<N>& a, double c) { return a + (-c); }
template <int N>
inline Jet<N> operator-(double c, const Jet<N>& a) { return (-a) + c; }
template <int N>
inline Jet<N> operator*(const Jet<N>& a, double c) {
  Jet<N> r;
  r.v = a.v * c;
  for (int i = 0; i < N; ++i) r.g[i] = a.g[i] * c;
  for (int k = 0; k < Jet<N>::kHessianSize; ++k) r.h[k] = a.h[k] * c;
  return r;
}
template <int N>
inline Jet<N> operator*(double c, const Jet<N>& a) { return a * c; }
template <int N>
inline Jet<N> operator/(const Jet<N>& a, double c) { return a * (1.0 / c); }
template <int N>
inline Jet<N> operator/(double c, const Jet<N>& a) {
  const double ia = 1.0 / a.v;
  return Chain(a, c * ia, -c * ia * ia, 2.0 * c * ia * ia * ia);
}

template <int N>
inline Jet<N> sin(const Jet<N>& a) {
  const double s = std::sin(a.v);
  return Chain(a, s, std::cos(a.v), -s);
}
template <int N>
inline Jet<N> cos(const Jet<N>& a) {
  const double c = std::cos(a.v);
  return Chain(a, c, -std::sin(a.v), -c);
}
template <int N>
inline Jet<N> tan(const Jet<N>& a) {
  const double t = std::tan(a.v), d1 = 1.0 + t * t;
  return Chain(a, t, d1, 2.0 * t * d1);
}
template <int N>
inline Jet<N> atan(const Jet<N>& a) {
  const double d1 = 1.0 / (1.0 + a.v * a.v);
  return Chain(a, std::atan(a.v), d1, -2.0 * a.v * d1 * d1);
}
template <int N>
inline Jet<N> tanh(const Jet<N>& a) {
  const double t = std::tanh(a.v), d1 = 1.0 - t * t;
  return Chain(a, t, d1, -2.0 * t * d1);
}
template <int N>
inline Jet<N> exp(const Jet<N>& a) {
  const double e = std::exp(a.v);
  return Chain(a, e, e, e);
}
template <int N>
inline Jet<N> log(const Jet<N>& a) {
  const double ia = 1.0 / a.v;
  return Chain(a, std::log(a.v), ia, -ia * ia);
}
template <int N>
inline Jet<N> sqrt(const Jet<N>& a) {
  const double s = std::sqrt(a.v);
  return Chain(a, s, 0.5 / s, -0.25 / (s * a.v));
}
template <int N>
inline Jet<N> sqr(const Jet<N>& a) {
  return Chain(a, a.v * a.v, 2.0 * a.v, 2.0);
}
// abs'(0) = +1 (the reward DSL's convention); the kink has no second derivative.
template <int N>
inline Jet<N> abs(const Jet<N>& a) {
  return a.v < 0 ? -a : a;
}
template <int N>
inline Jet<N> atan2(const Jet<N>& y, const Jet<N>& x) {
  const double r2 = x.v * x.v + y.v * y.v;
  if (r2 == 0) return Jet<N>(std::atan2(y.v, x.v));  // no direction at the origin
  const double i2 = 1.0 / (r2 * r2);
  return Chain2(y, x, std::atan2(y.v, x.v), x.v / r2, -y.v / r2, -2.0 * x.v * y.v * i2,
                (y.v * y.v - x.v * x.v) * i2, 2.0 * x.v * y.v * i2);
}
template <int N>
inline Jet<N> hypot(const Jet<N>& a, const Jet<N>& b) {
  const double h = std::hypot(a.v, b.v);
  if (h == 0) return Jet<N>(0.0);
  const double ih = 1.0 / h, ih3 = ih * ih * ih;
  return Chain2(a, b, h, a.v * ih, b.v * ih, b.v * b.v * ih3, -a.v * b.v * ih3,
                a.v * a.v * ih3);
}
template <int N>
inline bool HasDerivative(const Jet<N>& a) {
  for (int i = 0; i < N; ++i) {
    if (a.g[i] != 0.0) return true;
  }
  return false;
}
template <int N>
inline Jet<N> pow(const Jet<N>& a, const Jet<N>& b) {
  const double p = std::pow(a.v, b.v);
  if (!HasDerivative(b)) {
    // Constant exponent: no log(a), so negative bases with integer exponents work.
    if (!HasDerivative(a)) return Jet<N>(p);
    const double e = b.v;
    return Chain(a, p, e * std::pow(a.v, e - 1), e * (e - 1) * std::pow(a.v, e - 2));
  }
  // General case through exp(b log a); needs a > 0 like the real function's derivative.
  const double la = std::log(a.v), ia = 1.0 / a.v;
  return Chain2(a, b, p, b.v * p * ia, p * la, p * b.v * (b.v - 1) * ia * ia,
                p * ia * (1.0 + b.v * la), p * la * la);
}

// atan(t)/t, smooth at 0 (Taylor branch below |t| = 1e-3: error < 1e-16 relative).
template <class S>
S AtanOverX(const S& t) {
  using std::atan;
  using std::abs;
  if (std::abs(ValueOf(t)) < 1e-3) {
    const S t2 = t * t;
    return 1.0 - t2 * (1.0 / 3.0) + t2 * t2 * (1.0 / 5.0);
  }
  return atan(t) / t;
}

}  // namespace ra::solvers
