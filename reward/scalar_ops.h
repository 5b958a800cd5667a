// The per-scalar operations the one templated evaluator (evaluator.h) calls: Ops<S> for
// S = double (simulation), Dual<N> (first-order gradients) and Interval (static audit). Another
// scalar type plugs in by specialising Ops (tests/reward/eigen_autodiff.h does it for
// Eigen's AutoDiffScalar).
//
// Semantics shared by all scalars (and therefore by constant folding):
//  - bools are numbers 0/1; a condition is true when nonzero;
//  - min/max propagate NaN; sign(0) = 0; clamp(x, lo, hi) = min(max(x, lo), hi), so it is
//    defined (= hi) even when lo > hi;
//  - abs'(0) = +1 and min/max take the derivative of the selected argument (ties: first).
#pragma once

#include <cmath>

#include "reward/dsl_trig.h"
#include "reward/dual.h"
#include "reward/interval.h"

namespace ra::reward {

template <class S>
struct Ops;  // specialised per scalar type

// Comparisons, logic and selection for scalars that carry one value (double, Dual, ...):
// decided on the value alone. Derived must provide `static double Value(const S&)`.
template <class S, class Derived>
struct PointLogic {
  static double V(const S& x) { return Derived::Value(x); }
  static S Lt(const S& a, const S& b) { return S(V(a) < V(b) ? 1.0 : 0.0); }
  static S Le(const S& a, const S& b) { return S(V(a) <= V(b) ? 1.0 : 0.0); }
  static S Eq(const S& a, const S& b) { return S(V(a) == V(b) ? 1.0 : 0.0); }
  static S Not(const S& a) { return S(V(a) != 0 ? 0.0 : 1.0); }
  static S And(const S& a, const S& b) { return S(V(a) != 0 && V(b) != 0 ? 1.0 : 0.0); }
  static S Or(const S& a, const S& b) { return S(V(a) != 0 || V(b) != 0 ? 1.0 : 0.0); }
  static const S& Select(const S& c, const S& a, const S& b) { return V(c) != 0 ? a : b; }
  static const S& Min(const S& a, const S& b) {
    return (V(a) <= V(b) || std::isnan(V(a))) ? a : b;
  }
  static const S& Max(const S& a, const S& b) {
    return (V(a) >= V(b) || std::isnan(V(a))) ? a : b;
  }
};

template <>
struct Ops<double> : PointLogic<double, Ops<double>> {
  static double Value(double x) { return x; }
  static double Neg(double a) { return -a; }
  static double Add(double a, double b) { return a + b; }
  static double Sub(double a, double b) { return a - b; }
  static double Mul(double a, double b) { return a * b; }
  static double Div(double a, double b) { return a / b; }
  static double Pow(double a, double b) { return std::pow(a, b); }
  static double Sqr(double a) { return a * a; }
  static double Abs(double a) { return std::abs(a); }
  static double Sqrt(double a) { return std::sqrt(a); }
  static double Exp(double a) { return std::exp(a); }
  static double Log(double a) { return std::log(a); }
  static double Sin(double a) { return DslSin(a); }
  static double Cos(double a) { return DslCos(a); }
  static double Tan(double a) { return std::tan(a); }
  static double Tanh(double a) { return std::tanh(a); }
  static double Atan(double a) { return std::atan(a); }
  static double Atan2(double y, double x) { return std::atan2(y, x); }
  static double Sign(double a) { return a > 0 ? 1.0 : (a < 0 ? -1.0 : a * 0.0); }
  static double Hypot(double a, double b) { return std::hypot(a, b); }
};

template <int N>
struct Ops<Dual<N>> : PointLogic<Dual<N>, Ops<Dual<N>>> {
  using D = Dual<N>;
  static double Value(const D& x) { return x.v; }
  static D Neg(const D& a) { return -a; }
  static D Add(const D& a, const D& b) { return a + b; }
  static D Sub(const D& a, const D& b) { return a - b; }
  static D Mul(const D& a, const D& b) { return a * b; }
  static D Div(const D& a, const D& b) { return a / b; }
  static D Pow(const D& a, const D& b) {
    const double v = std::pow(a.v, b.v);
    // Skip a term whose direction is zero so that e.g. pow(-2, 3) or pow(0, 2) do not
    // pick up NaN from log(a) or 0 * inf.
    const double ca = HasDerivative(a) ? b.v * std::pow(a.v, b.v - 1) : 0.0;
    const double cb = HasDerivative(b) ? v * std::log(a.v) : 0.0;
    return Chain2(v, ca, a, cb, b);
  }
  static D Sqr(const D& a) { return Chain(a.v * a.v, 2 * a.v, a); }
  static D Abs(const D& a) { return a.v < 0 ? -a : a; }
  static D Sqrt(const D& a) {
    const double s = std::sqrt(a.v);
    return Chain(s, 0.5 / s, a);
  }
  static D Exp(const D& a) {
    const double e = std::exp(a.v);
    return Chain(e, e, a);
  }
  static D Log(const D& a) { return Chain(std::log(a.v), 1.0 / a.v, a); }
  static D Sin(const D& a) { return Chain(DslSin(a.v), DslCos(a.v), a); }
  static D Cos(const D& a) { return Chain(DslCos(a.v), -DslSin(a.v), a); }
  static D Tan(const D& a) {
    const double t = std::tan(a.v);
    return Chain(t, 1 + t * t, a);
  }
  static D Tanh(const D& a) {
    const double t = std::tanh(a.v);
    return Chain(t, 1 - t * t, a);
  }
  static D Atan(const D& a) { return Chain(std::atan(a.v), 1.0 / (1 + a.v * a.v), a); }
  static D Atan2(const D& y, const D& x) {
    const double r2 = x.v * x.v + y.v * y.v;
    if (r2 == 0) return D(std::atan2(y.v, x.v));  // no direction at the origin
    return Chain2(std::atan2(y.v, x.v), x.v / r2, y, -y.v / r2, x);
  }
  static D Sign(const D& a) { return D(Ops<double>::Sign(a.v)); }
  static D Hypot(const D& a, const D& b) {
    const double h = std::hypot(a.v, b.v);
    if (h == 0) return D(0.0);
    return Chain2(h, a.v / h, a, b.v / h, b);
  }
};

template <>
struct Ops<Interval> {
  using I = Interval;
  static I Neg(const I& a) { return interval::Neg(a); }
  static I Add(const I& a, const I& b) { return interval::Add(a, b); }
  static I Sub(const I& a, const I& b) { return interval::Sub(a, b); }
  static I Mul(const I& a, const I& b) { return interval::Mul(a, b); }
  static I Div(const I& a, const I& b) { return interval::Div(a, b); }
  static I Pow(const I& a, const I& b) { return interval::Pow(a, b); }
  static I Sqr(const I& a) { return interval::Sqr(a); }
  static I Abs(const I& a) { return interval::Abs(a); }
  static I Sqrt(const I& a) { return interval::Sqrt(a); }
  static I Exp(const I& a) { return interval::Exp(a); }
  static I Log(const I& a) { return interval::Log(a); }
  static I Sin(const I& a) { return interval::Sin(a); }
  static I Cos(const I& a) { return interval::Cos(a); }
  static I Tan(const I& a) { return interval::Tan(a); }
  static I Tanh(const I& a) { return interval::Tanh(a); }
  static I Atan(const I& a) { return interval::Atan(a); }
  static I Atan2(const I& y, const I& x) { return interval::Atan2(y, x); }
  static I Sign(const I& a) { return interval::Sign(a); }
  static I Hypot(const I& a, const I& b) { return interval::Hypot(a, b); }
  static I Min(const I& a, const I& b) { return interval::Min(a, b); }
  static I Max(const I& a, const I& b) { return interval::Max(a, b); }
  static I Lt(const I& a, const I& b) { return interval::Lt(a, b); }
  static I Le(const I& a, const I& b) { return interval::Le(a, b); }
  static I Eq(const I& a, const I& b) { return interval::Eq(a, b); }
  static I Not(const I& a) { return interval::Not(a); }
  static I And(const I& a, const I& b) { return interval::And(a, b); }
  static I Or(const I& a, const I& b) { return interval::Or(a, b); }
  static I Select(const I& c, const I& a, const I& b) { return interval::Select(c, a, b); }
};

}  // namespace ra::reward
