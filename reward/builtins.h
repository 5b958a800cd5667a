// The DSL's built-in functions: name, arity and the instruction each compiles to.
#pragma once

#include <optional>
#include <span>
#include <string_view>

#include "reward/program.h"

namespace ra::reward {

struct Builtin {
  std::string_view name;
  int arity;
  Op op;
  std::string_view signature;  // for messages: "clamp(x, lo, hi)"
};

std::span<const Builtin> Builtins();
std::optional<Builtin> FindBuiltin(std::string_view name);

// The smoothed instruction replacing `op` in the in-lane program, or `op` itself.
Op SmoothedOp(Op op);

}  // namespace ra::reward
