// Closed interval [lo, hi] of doubles for the static audit. Every operation returns an
// enclosure of all results for operands inside its argument intervals, rounded outward
// by one or two ulps so that libm rounding can never put a real sample outside it.
// [-inf, +inf] ("Entire") doubles as "may be undefined (NaN) somewhere in the box".
// Bools are the intervals {0}, {1} and [0, 1] (= either).
#pragma once

#include <limits>

namespace ra::reward {

struct Interval {
  double lo;
  double hi;

  Interval() = default;  // uninitialised like double (evaluation frames)
  Interval(double x) : lo(x), hi(x) {}  // NOLINT: implicit, a constant is a point
  Interval(double l, double h) : lo(l), hi(h) {}

  static Interval Entire() {
    return {-std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
  }
  bool IsFinite() const;
  bool IsPoint() const { return lo == hi; }
  bool Contains(double x) const { return lo <= x && x <= hi; }
};

Interval Hull(const Interval& a, const Interval& b);

namespace interval {

Interval Neg(const Interval& a);
Interval Add(const Interval& a, const Interval& b);
Interval Sub(const Interval& a, const Interval& b);
Interval Mul(const Interval& a, const Interval& b);
Interval Div(const Interval& a, const Interval& b);
Interval Pow(const Interval& a, const Interval& b);
Interval Sqr(const Interval& a);
Interval Abs(const Interval& a);
Interval Sqrt(const Interval& a);
Interval Exp(const Interval& a);
Interval Log(const Interval& a);
Interval Sin(const Interval& a);
Interval Cos(const Interval& a);
Interval Tan(const Interval& a);
Interval Tanh(const Interval& a);
Interval Atan(const Interval& a);
Interval Atan2(const Interval& y, const Interval& x);
Interval Min(const Interval& a, const Interval& b);
Interval Max(const Interval& a, const Interval& b);
Interval Sign(const Interval& a);
Interval Hypot(const Interval& a, const Interval& b);

// Three-valued logic on {0}, {1}, [0, 1].
Interval Lt(const Interval& a, const Interval& b);
Interval Le(const Interval& a, const Interval& b);
Interval Eq(const Interval& a, const Interval& b);
Interval Not(const Interval& a);
Interval And(const Interval& a, const Interval& b);
Interval Or(const Interval& a, const Interval& b);
// c ? a : b; the hull of both when c may be either.
Interval Select(const Interval& c, const Interval& a, const Interval& b);

}  // namespace interval
}  // namespace ra::reward
