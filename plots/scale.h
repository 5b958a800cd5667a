// Linear scales and "nice" axis ticks (1, 2, 2.5, 5 × 10^k steps).
#pragma once

#include <string>
#include <vector>

namespace ra::plots {

// A rectangle in SVG user units (y grows downwards).
struct Rect {
  double x = 0;  // left, px
  double y = 0;  // top, px
  double w = 0;  // width, px
  double h = 0;  // height, px
  double right() const { return x + w; }
  double bottom() const { return y + h; }
};

// Maps the domain [d0, d1] onto the range [r0, r1]; a degenerate domain maps to the
// middle of the range.
class LinearScale {
 public:
  LinearScale() = default;
  LinearScale(double d0, double d1, double r0, double r1) : d0_(d0), d1_(d1), r0_(r0), r1_(r1) {}
  double operator()(double v) const;
  double d0() const { return d0_; }
  double d1() const { return d1_; }

 private:
  double d0_ = 0, d1_ = 1, r0_ = 0, r1_ = 1;
};

struct Ticks {
  double lo = 0;              // domain start, extended outwards to a tick
  double hi = 1;              // domain end, extended outwards to a tick
  double step = 1;            // tick spacing
  std::vector<double> values; // tick positions from lo to hi
};

// About `target` ticks covering [lo, hi] (lo == hi or non-finite values handled).
Ticks NiceTicks(double lo, double hi, int target = 6);

// Tick label with as many decimals as `step` needs ("0.25", "1000", "1.5e+06").
std::string TickLabel(double value, double step);

// Min and max of the finite values (nullopt-free: {0, 1} when there are none).
struct Extent {
  double lo = 0;
  double hi = 1;
  bool any = false;  // at least one finite value was seen
  void Add(double v);
};

}  // namespace ra::plots
