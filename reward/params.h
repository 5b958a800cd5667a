// Tunable parameters of a spec (`param NAME = VALUE in [LO, HI];`) and overrides of them.
#pragma once

#include <functional>
#include <map>
#include <string>

#include "common/error.h"

namespace ra::reward {

struct ParamInfo {
  std::string name;
  double value = 0;        // effective value (declared, or the override)
  double lo = 0, hi = 0;   // declared range; -inf/+inf when the spec gives none
  bool has_range = false;  // the spec declared `in [lo, hi]`
  Span span;               // position of the name in the source
};

// name -> value; every override must name a declared parameter and lie in its range.
using ParamOverrides = std::map<std::string, double, std::less<>>;

}  // namespace ra::reward
