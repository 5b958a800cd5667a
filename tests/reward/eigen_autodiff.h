// Ops<S> for Eigen's AutoDiffScalar with a fixed-size derivative vector, so the evaluator
// also runs on it. Production code uses Dual<N>; this lives with the tests that check it
// against finite differences (autodiff_test.cc) and is the measured alternative to Dual<N>
// in bench/bench_reward.cc:
// Eigen has no atan, and its atan2 returns a dynamically sized (heap) derivative, so both
// are written here with fixed-size results, as are pow with an active exponent, hypot
// and sign.
#pragma once

#include <cmath>

#include <Eigen/Core>  // must precede the unsupported module
#include <unsupported/Eigen/AutoDiff>

#include "reward/scalar_ops.h"

namespace ra::reward {

template <int N>
using EigenAD = Eigen::AutoDiffScalar<Eigen::Matrix<double, N, 1>>;

template <int N>
struct Ops<EigenAD<N>> : PointLogic<EigenAD<N>, Ops<EigenAD<N>>> {
  using AD = EigenAD<N>;
  using Vec = Eigen::Matrix<double, N, 1>;
  static double Value(const AD& x) { return x.value(); }
  static AD Neg(const AD& a) { return -a; }
  static AD Add(const AD& a, const AD& b) { return a + b; }
  static AD Sub(const AD& a, const AD& b) { return a - b; }
  static AD Mul(const AD& a, const AD& b) { return a * b; }
  static AD Div(const AD& a, const AD& b) { return a / b; }
  static AD Sqr(const AD& a) { return a * a; }
  static AD Abs(const AD& a) { return a.value() < 0 ? AD(-a) : a; }
  static AD Sqrt(const AD& a) { return Eigen::sqrt(a); }
  static AD Exp(const AD& a) { return Eigen::exp(a); }
  static AD Log(const AD& a) { return Eigen::log(a); }
  static AD Sin(const AD& a) { return AD(DslSin(a.value()), Vec(a.derivatives() * DslCos(a.value()))); }
  static AD Cos(const AD& a) { return AD(DslCos(a.value()), Vec(a.derivatives() * -DslSin(a.value()))); }
  static AD Tan(const AD& a) { return Eigen::tan(a); }
  static AD Tanh(const AD& a) { return Eigen::tanh(a); }
  static AD Atan(const AD& a) {
    return AD(std::atan(a.value()), Vec(a.derivatives() / (1 + a.value() * a.value())));
  }
  static AD Atan2(const AD& y, const AD& x) {
    const double r2 = x.value() * x.value() + y.value() * y.value();
    if (r2 == 0) return AD(std::atan2(y.value(), x.value()));
    return AD(std::atan2(y.value(), x.value()),
              Vec((y.derivatives() * x.value() - x.derivatives() * y.value()) / r2));
  }
  static AD Pow(const AD& a, const AD& b) {
    const double v = std::pow(a.value(), b.value());
    Vec d = Vec::Zero();
    if (!a.derivatives().isZero(0)) d += a.derivatives() * (b.value() * std::pow(a.value(), b.value() - 1));
    if (!b.derivatives().isZero(0)) d += b.derivatives() * (v * std::log(a.value()));
    return AD(v, d);
  }
  static AD Sign(const AD& a) { return AD(Ops<double>::Sign(a.value())); }
  static AD Hypot(const AD& a, const AD& b) {
    const double h = std::hypot(a.value(), b.value());
    if (h == 0) return AD(0.0);
    return AD(h, Vec((a.derivatives() * a.value() + b.derivatives() * b.value()) / h));
  }
};

}  // namespace ra::reward
