#include "reward/program.h"

namespace ra::reward {

int OpArity(Op op) {
  switch (op) {
    case Op::kNeg: case Op::kSqr: case Op::kNot: case Op::kAbs: case Op::kSqrt:
    case Op::kExp: case Op::kLog: case Op::kSin: case Op::kCos: case Op::kTan:
    case Op::kTanh: case Op::kAtan: case Op::kSign: case Op::kSmoothAbs:
    case Op::kSmoothSign:
      return 1;
    case Op::kSelect: case Op::kClamp: case Op::kSmoothClamp:
      return 3;
    default:
      return 2;
  }
}

std::string_view OpName(Op op) {
  switch (op) {
    case Op::kNeg: return "neg";
    case Op::kAdd: return "add";
    case Op::kSub: return "sub";
    case Op::kMul: return "mul";
    case Op::kDiv: return "div";
    case Op::kPow: return "pow";
    case Op::kSqr: return "sqr";
    case Op::kLt: return "lt";
    case Op::kLe: return "le";
    case Op::kGt: return "gt";
    case Op::kGe: return "ge";
    case Op::kEq: return "eq";
    case Op::kNe: return "ne";
    case Op::kNot: return "not";
    case Op::kAnd: return "and";
    case Op::kOr: return "or";
    case Op::kSelect: return "select";
    case Op::kAbs: return "abs";
    case Op::kSqrt: return "sqrt";
    case Op::kExp: return "exp";
    case Op::kLog: return "log";
    case Op::kSin: return "sin";
    case Op::kCos: return "cos";
    case Op::kTan: return "tan";
    case Op::kTanh: return "tanh";
    case Op::kAtan: return "atan";
    case Op::kAtan2: return "atan2";
    case Op::kMin: return "min";
    case Op::kMax: return "max";
    case Op::kClamp: return "clamp";
    case Op::kSign: return "sign";
    case Op::kHypot: return "hypot";
    case Op::kSmoothAbs: return "smooth_abs";
    case Op::kSmoothMin: return "smooth_min";
    case Op::kSmoothMax: return "smooth_max";
    case Op::kSmoothClamp: return "smooth_clamp";
    case Op::kSmoothSign: return "smooth_sign";
  }
  return "?";
}

}  // namespace ra::reward
