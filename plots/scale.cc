#include "plots/scale.h"

#include <algorithm>
#include <cmath>
#include <charconv>

namespace ra::plots {

double LinearScale::operator()(double v) const {
  if (d1_ == d0_) return 0.5 * (r0_ + r1_);
  return r0_ + (v - d0_) / (d1_ - d0_) * (r1_ - r0_);
}

Ticks NiceTicks(double lo, double hi, int target) {
  if (!std::isfinite(lo) || !std::isfinite(hi)) lo = 0, hi = 1;
  if (lo > hi) std::swap(lo, hi);
  if (hi - lo < 1e-12 * std::max(1.0, std::abs(hi))) {
    const double pad = lo == 0 ? 1.0 : std::abs(lo) * 0.1;
    lo -= pad;
    hi += pad;
  }
  target = std::max(2, target);
  const double raw = (hi - lo) / target;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  double step = 10 * mag;
  for (double m : {1.0, 2.0, 2.5, 5.0, 10.0}) {
    if (m * mag >= raw) {
      step = m * mag;
      break;
    }
  }
  Ticks t;
  t.step = step;
  t.lo = std::floor(lo / step + 1e-9) * step;
  t.hi = std::ceil(hi / step - 1e-9) * step;
  const int n = static_cast<int>(std::lround((t.hi - t.lo) / step));
  for (int i = 0; i <= n; ++i) {
    const double v = t.lo + i * step;
    t.values.push_back(std::abs(v) < step * 1e-9 ? 0.0 : v);
  }
  return t;
}

std::string TickLabel(double value, double step) {
  // std::to_chars: locale-independent, unlike printf.
  char buf[64];
  const double a = std::max(std::abs(value), std::abs(step));
  std::to_chars_result res;
  if (a >= 1e6 || (a != 0 && a < 1e-3)) {
    res = std::to_chars(buf, buf + sizeof buf, value, std::chars_format::general, 3);
  } else {
    int decimals = 0;
    for (double s = step; decimals < 6 && std::abs(s - std::round(s)) > 1e-9 * std::max(1.0, s);
         s *= 10) {
      ++decimals;
    }
    res = std::to_chars(buf, buf + sizeof buf, value, std::chars_format::fixed, decimals);
  }
  std::string s(buf, res.ptr);
  if (s.size() > 1 && s[0] == '-' && s.find_first_not_of("-0.") == std::string::npos) s.erase(0, 1);
  return s;
}

void Extent::Add(double v) {
  if (!std::isfinite(v)) return;
  if (!any) {
    lo = hi = v;
    any = true;
  } else {
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
}

}  // namespace ra::plots
