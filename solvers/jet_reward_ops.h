// Lets the reward DSL's one templated evaluator (reward/evaluator.h) run over Jet<N>, so
// a candidate reward's value, gradient and Hessian come from the same compiled program
// the simulator scores with. Comparisons, logic, ?:, min and max decide on the value
// alone (reward::PointLogic); the non-smooth functions keep the DSL's conventions
// (abs'(0) = +1, sign' = 0), and the MPC evaluates the smoothed in-lane program anyway.
#pragma once

#include <cmath>

#include "reward/scalar_ops.h"
#include "solvers/jet.h"

namespace ra::reward {

template <int N>
struct Ops<solvers::Jet<N>> : PointLogic<solvers::Jet<N>, Ops<solvers::Jet<N>>> {
  using J = solvers::Jet<N>;
  static double Value(const J& x) { return x.v; }
  static J Neg(const J& a) { return -a; }
  static J Add(const J& a, const J& b) { return a + b; }
  static J Sub(const J& a, const J& b) { return a - b; }
  static J Mul(const J& a, const J& b) { return a * b; }
  static J Div(const J& a, const J& b) { return a / b; }
  static J Pow(const J& a, const J& b) { return solvers::pow(a, b); }
  static J Sqr(const J& a) { return solvers::sqr(a); }
  static J Abs(const J& a) { return solvers::abs(a); }
  static J Sqrt(const J& a) { return solvers::sqrt(a); }
  static J Exp(const J& a) { return solvers::exp(a); }
  static J Log(const J& a) { return solvers::log(a); }
  // The DSL's own cos and sin (reward/dsl_trig.h), so a reward's value is the simulator's.
  static J Sin(const J& a) {
    const double s = DslSin(a.v);
    return solvers::Chain(a, s, DslCos(a.v), -s);
  }
  static J Cos(const J& a) {
    const double c = DslCos(a.v);
    return solvers::Chain(a, c, -DslSin(a.v), -c);
  }
  static J Tan(const J& a) { return solvers::tan(a); }
  static J Tanh(const J& a) { return solvers::tanh(a); }
  static J Atan(const J& a) { return solvers::atan(a); }
  static J Atan2(const J& y, const J& x) { return solvers::atan2(y, x); }
  static J Sign(const J& a) { return J(Ops<double>::Sign(a.v)); }
  static J Hypot(const J& a, const J& b) { return solvers::hypot(a, b); }
};

}  // namespace ra::reward
