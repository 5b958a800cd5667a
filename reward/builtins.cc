#include "reward/builtins.h"

#include <array>

namespace ra::reward {
namespace {

constexpr std::array<Builtin, 16> kBuiltins = {{
    {"abs", 1, Op::kAbs, "abs(x)"},
    {"sqrt", 1, Op::kSqrt, "sqrt(x)"},
    {"exp", 1, Op::kExp, "exp(x)"},
    {"log", 1, Op::kLog, "log(x)"},
    {"sin", 1, Op::kSin, "sin(x)"},
    {"cos", 1, Op::kCos, "cos(x)"},
    {"tan", 1, Op::kTan, "tan(x)"},
    {"tanh", 1, Op::kTanh, "tanh(x)"},
    {"atan", 1, Op::kAtan, "atan(x)"},
    {"atan2", 2, Op::kAtan2, "atan2(y, x)"},
    {"min", 2, Op::kMin, "min(a, b)"},
    {"max", 2, Op::kMax, "max(a, b)"},
    {"clamp", 3, Op::kClamp, "clamp(x, lo, hi)"},
    {"pow", 2, Op::kPow, "pow(x, y)"},
    {"sign", 1, Op::kSign, "sign(x)"},
    {"hypot", 2, Op::kHypot, "hypot(x, y)"},
}};

}  // namespace

std::span<const Builtin> Builtins() { return kBuiltins; }

std::optional<Builtin> FindBuiltin(std::string_view name) {
  for (const Builtin& b : kBuiltins) {
    if (b.name == name) return b;
  }
  return std::nullopt;
}

Op SmoothedOp(Op op) {
  switch (op) {
    case Op::kAbs: return Op::kSmoothAbs;
    case Op::kMin: return Op::kSmoothMin;
    case Op::kMax: return Op::kSmoothMax;
    case Op::kClamp: return Op::kSmoothClamp;
    case Op::kSign: return Op::kSmoothSign;
    default: return op;
  }
}

}  // namespace ra::reward
