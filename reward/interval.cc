#include "reward/interval.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace ra::reward {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kPi = std::numbers::pi;

// Outward rounding by `ulps` on each side; NaN anywhere means "undefined somewhere".
Interval Out(double lo, double hi, int ulps = 1) {
  if (std::isnan(lo) || std::isnan(hi)) return Interval::Entire();
  for (int i = 0; i < ulps; ++i) {
    lo = std::nextafter(lo, -kInf);
    hi = std::nextafter(hi, kInf);
  }
  return {lo, hi};
}

bool HasNan(const Interval& a) { return std::isnan(a.lo) || std::isnan(a.hi); }

// Product where 0 * inf counts as 0: interval endpoints at infinity stand for "large",
// and zero times any real number is zero.
double SafeMul(double x, double y) { return (x == 0 || y == 0) ? 0.0 : x * y; }

Interval MinMax4(double a, double b, double c, double d, int ulps) {
  return Out(std::min({a, b, c, d}), std::max({a, b, c, d}), ulps);
}

// True when some k*period + phase lies in [lo, hi] (with a hair of slack for rounding
// of the division: an extra extremum only widens the result, which stays valid).
bool HitsLattice(double lo, double hi, double phase, double period) {
  const double k = std::ceil((lo - phase) / period - 1e-12);
  return k * period + phase <= hi + 1e-12 * (1 + std::abs(hi));
}

Interval NonNegative(Interval r) {
  r.lo = std::max(r.lo, 0.0);
  return r;
}

double Magnitude(const Interval& a) { return std::max(std::abs(a.lo), std::abs(a.hi)); }
double Mignitude(const Interval& a) {
  if (a.lo <= 0 && a.hi >= 0) return 0;
  return std::min(std::abs(a.lo), std::abs(a.hi));
}

const Interval kTrue{1.0, 1.0};
const Interval kFalse{0.0, 0.0};
const Interval kEither{0.0, 1.0};

// Integer power n of a, n != 0, by monotonicity (odd) or through |a| (even).
Interval PowInt(const Interval& a, double n) {
  if (n < 0) return interval::Div(Interval(1.0), PowInt(a, -n));
  const bool even = std::fmod(n, 2.0) == 0;
  if (!even) return Out(std::pow(a.lo, n), std::pow(a.hi, n), 2);
  const double lo = std::pow(Mignitude(a), n), hi = std::pow(Magnitude(a), n);
  return NonNegative(Out(lo, hi, 2));
}

}  // namespace

bool Interval::IsFinite() const { return std::isfinite(lo) && std::isfinite(hi); }

Interval Hull(const Interval& a, const Interval& b) {
  if (HasNan(a) || HasNan(b)) return Interval::Entire();
  return {std::min(a.lo, b.lo), std::max(a.hi, b.hi)};
}

namespace interval {

Interval Neg(const Interval& a) { return {-a.hi, -a.lo}; }
Interval Add(const Interval& a, const Interval& b) { return Out(a.lo + b.lo, a.hi + b.hi); }
Interval Sub(const Interval& a, const Interval& b) { return Out(a.lo - b.hi, a.hi - b.lo); }

Interval Mul(const Interval& a, const Interval& b) {
  return MinMax4(SafeMul(a.lo, b.lo), SafeMul(a.lo, b.hi), SafeMul(a.hi, b.lo),
                 SafeMul(a.hi, b.hi), 1);
}

Interval Div(const Interval& a, const Interval& b) {
  if (b.lo <= 0 && b.hi >= 0) return Interval::Entire();  // x/0 is inf or NaN
  return MinMax4(a.lo / b.lo, a.lo / b.hi, a.hi / b.lo, a.hi / b.hi, 1);
}

Interval Pow(const Interval& a, const Interval& b) {
  if (HasNan(a) || HasNan(b)) return Interval::Entire();
  if (b.IsPoint() && std::isfinite(b.lo) && std::trunc(b.lo) == b.lo) {
    if (b.lo == 0) return Interval(1.0);  // pow(x, 0) == 1 for every x, even NaN
    return PowInt(a, b.lo);
  }
  if (a.lo < 0) return Interval::Entire();  // negative base, fractional power: NaN
  // For a >= 0, a^b is monotone in each argument, so its extremes sit at the corners.
  return NonNegative(MinMax4(std::pow(a.lo, b.lo), std::pow(a.lo, b.hi), std::pow(a.hi, b.lo),
                             std::pow(a.hi, b.hi), 2));
}

Interval Sqr(const Interval& a) {
  const double lo = Mignitude(a), hi = Magnitude(a);
  return NonNegative(Out(lo * lo, hi * hi));
}

Interval Abs(const Interval& a) {
  if (HasNan(a)) return Interval::Entire();
  return {Mignitude(a), Magnitude(a)};
}

Interval Sqrt(const Interval& a) {
  if (HasNan(a) || a.lo < 0) return Interval::Entire();
  return NonNegative(Out(std::sqrt(a.lo), std::sqrt(a.hi)));
}

Interval Exp(const Interval& a) { return NonNegative(Out(std::exp(a.lo), std::exp(a.hi), 2)); }

Interval Log(const Interval& a) {
  if (HasNan(a) || a.lo < 0) return Interval::Entire();
  return Out(std::log(a.lo), std::log(a.hi), 2);
}

Interval Cos(const Interval& a) {
  if (!a.IsFinite() || a.hi - a.lo >= 2 * kPi) return {-1.0, 1.0};
  double lo = std::min(std::cos(a.lo), std::cos(a.hi));
  double hi = std::max(std::cos(a.lo), std::cos(a.hi));
  if (HitsLattice(a.lo, a.hi, 0.0, 2 * kPi)) hi = 1.0;   // maxima at 2k*pi
  if (HitsLattice(a.lo, a.hi, kPi, 2 * kPi)) lo = -1.0;  // minima at (2k+1)*pi
  const Interval r = Out(lo, hi, 2);
  return {std::max(r.lo, -1.0), std::min(r.hi, 1.0)};
}

Interval Sin(const Interval& a) {
  if (!a.IsFinite() || a.hi - a.lo >= 2 * kPi) return {-1.0, 1.0};
  double lo = std::min(std::sin(a.lo), std::sin(a.hi));
  double hi = std::max(std::sin(a.lo), std::sin(a.hi));
  if (HitsLattice(a.lo, a.hi, kPi / 2, 2 * kPi)) hi = 1.0;
  if (HitsLattice(a.lo, a.hi, -kPi / 2, 2 * kPi)) lo = -1.0;
  const Interval r = Out(lo, hi, 2);
  return {std::max(r.lo, -1.0), std::min(r.hi, 1.0)};
}

Interval Tan(const Interval& a) {
  if (!a.IsFinite() || a.hi - a.lo >= kPi) return Interval::Entire();
  if (HitsLattice(a.lo, a.hi, kPi / 2, kPi)) return Interval::Entire();  // a pole inside
  return Out(std::tan(a.lo), std::tan(a.hi), 2);
}

Interval Tanh(const Interval& a) {
  const Interval r = Out(std::tanh(a.lo), std::tanh(a.hi), 2);
  return {std::max(r.lo, -1.0), std::min(r.hi, 1.0)};
}

Interval Atan(const Interval& a) {
  const Interval r = Out(std::atan(a.lo), std::atan(a.hi), 2);
  const double half_pi = std::nextafter(kPi / 2, kInf);
  return {std::max(r.lo, -half_pi), std::min(r.hi, half_pi)};
}

Interval Atan2(const Interval& y, const Interval& x) {
  if (HasNan(y) || HasNan(x)) return Interval::Entire();
  const Interval full{-std::nextafter(kPi, kInf), std::nextafter(kPi, kInf)};
  // Around the origin or across the branch cut (the negative x axis, where the angle
  // jumps from pi to -pi) the angle takes every value.
  if (x.lo <= 0 && y.lo <= 0 && y.hi >= 0) return full;
  // Elsewhere the angle is continuous over the box and its level sets are rays from the
  // origin, so its extremes are attained at the corners.
  return MinMax4(std::atan2(y.lo, x.lo), std::atan2(y.lo, x.hi), std::atan2(y.hi, x.lo),
                 std::atan2(y.hi, x.hi), 2);
}

Interval Min(const Interval& a, const Interval& b) {
  if (HasNan(a) || HasNan(b)) return Interval::Entire();
  return {std::min(a.lo, b.lo), std::min(a.hi, b.hi)};
}

Interval Max(const Interval& a, const Interval& b) {
  if (HasNan(a) || HasNan(b)) return Interval::Entire();
  return {std::max(a.lo, b.lo), std::max(a.hi, b.hi)};
}

Interval Sign(const Interval& a) {
  if (HasNan(a)) return Interval::Entire();
  const auto sign = [](double v) { return v > 0 ? 1.0 : (v < 0 ? -1.0 : 0.0); };
  return {sign(a.lo), sign(a.hi)};
}

Interval Hypot(const Interval& a, const Interval& b) {
  if (HasNan(a) || HasNan(b)) return Interval::Entire();
  return NonNegative(
      Out(std::hypot(Mignitude(a), Mignitude(b)), std::hypot(Magnitude(a), Magnitude(b))));
}

Interval Lt(const Interval& a, const Interval& b) {
  if (HasNan(a) || HasNan(b)) return kEither;
  if (a.hi < b.lo) return kTrue;
  if (a.lo >= b.hi) return kFalse;
  return kEither;
}

Interval Le(const Interval& a, const Interval& b) {
  if (HasNan(a) || HasNan(b)) return kEither;
  if (a.hi <= b.lo) return kTrue;
  if (a.lo > b.hi) return kFalse;
  return kEither;
}

Interval Eq(const Interval& a, const Interval& b) {
  if (HasNan(a) || HasNan(b)) return kEither;
  if (a.IsPoint() && b.IsPoint() && a.lo == b.lo) return kTrue;
  if (a.hi < b.lo || b.hi < a.lo) return kFalse;
  return kEither;
}

Interval Not(const Interval& a) { return {1.0 - a.hi, 1.0 - a.lo}; }
Interval And(const Interval& a, const Interval& b) {
  return {std::min(a.lo, b.lo), std::min(a.hi, b.hi)};
}
Interval Or(const Interval& a, const Interval& b) {
  return {std::max(a.lo, b.lo), std::max(a.hi, b.hi)};
}

Interval Select(const Interval& c, const Interval& a, const Interval& b) {
  if (c.lo > 0) return a;   // certainly true
  if (c.hi <= 0) return b;  // certainly false
  return Hull(a, b);
}

}  // namespace interval
}  // namespace ra::reward
