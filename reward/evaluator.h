// The one evaluator, templated on the scalar type S (double, Dual<N>, Interval, or any
// type with an Ops<S> specialisation): it runs a Program's straight-line code over a
// frame on the stack. No allocation, no virtual call, one switch per instruction.
#pragma once

#include <cstddef>

#include "reward/limits.h"
#include "reward/program.h"
#include "reward/scalar_ops.h"

namespace ra::reward {

// Smoothed replacements for the non-differentiable functions (in-lane program for the
// MPC): |x| ~ sqrt(x^2 + eps^2); max/min(a, b) ~ (a + b +/- |a - b|_eps) / 2;
// sign(x) ~ x / |x|_eps; clamp(x, lo, hi) ~ min_eps(max_eps(x, lo), hi).
// Each differs from the exact function by at most eps (|x|_eps - |x| <= eps).
template <class S>
struct Smooth {
  using O = Ops<S>;
  static S Abs(const S& x, double eps) { return O::Sqrt(O::Add(O::Sqr(x), S(eps * eps))); }
  static S Max(const S& a, const S& b, double eps) {
    return O::Mul(S(0.5), O::Add(O::Add(a, b), Abs(O::Sub(a, b), eps)));
  }
  static S Min(const S& a, const S& b, double eps) {
    return O::Mul(S(0.5), O::Sub(O::Add(a, b), Abs(O::Sub(a, b), eps)));
  }
  static S Sign(const S& x, double eps) { return O::Div(x, Abs(x, eps)); }
  static S Clamp(const S& x, const S& lo, const S& hi, double eps) {
    return Min(Max(x, lo, eps), hi, eps);
  }
};

// One instruction's result. Shared by the evaluator and constant folding (with
// S = double), so a folded constant is bit-identical to what evaluation would give.
template <class S>
inline S ApplyOp(Op op, const S& a, const S& b, const S& c, double eps) {
  using O = Ops<S>;
  switch (op) {
    case Op::kNeg: return O::Neg(a);
    case Op::kAdd: return O::Add(a, b);
    case Op::kSub: return O::Sub(a, b);
    case Op::kMul: return O::Mul(a, b);
    case Op::kDiv: return O::Div(a, b);
    case Op::kPow: return O::Pow(a, b);
    case Op::kSqr: return O::Sqr(a);
    case Op::kLt: return O::Lt(a, b);
    case Op::kLe: return O::Le(a, b);
    case Op::kGt: return O::Lt(b, a);
    case Op::kGe: return O::Le(b, a);
    case Op::kEq: return O::Eq(a, b);
    case Op::kNe: return O::Not(O::Eq(a, b));
    case Op::kNot: return O::Not(a);
    case Op::kAnd: return O::And(a, b);
    case Op::kOr: return O::Or(a, b);
    case Op::kSelect: return O::Select(a, b, c);
    case Op::kAbs: return O::Abs(a);
    case Op::kSqrt: return O::Sqrt(a);
    case Op::kExp: return O::Exp(a);
    case Op::kLog: return O::Log(a);
    case Op::kSin: return O::Sin(a);
    case Op::kCos: return O::Cos(a);
    case Op::kTan: return O::Tan(a);
    case Op::kTanh: return O::Tanh(a);
    case Op::kAtan: return O::Atan(a);
    case Op::kAtan2: return O::Atan2(a, b);
    case Op::kMin: return O::Min(a, b);
    case Op::kMax: return O::Max(a, b);
    case Op::kClamp: return O::Min(O::Max(a, b), c);
    case Op::kSign: return O::Sign(a);
    case Op::kHypot: return O::Hypot(a, b);
    case Op::kSmoothAbs: return Smooth<S>::Abs(a, eps);
    case Op::kSmoothMin: return Smooth<S>::Min(a, b, eps);
    case Op::kSmoothMax: return Smooth<S>::Max(a, b, eps);
    case Op::kSmoothClamp: return Smooth<S>::Clamp(a, b, c, eps);
    case Op::kSmoothSign: return Smooth<S>::Sign(a, eps);
  }
  return a;  // unreachable: every Op is handled above
}

// Called after each instruction with its index, operands and result (the audit uses it
// to locate divisions or logs that can blow up); the default does nothing and vanishes.
struct NoObserver {
  template <class S>
  void operator()(std::size_t, const S&, const S&, const S&, const S&) const {}
};

// Runs `program` with vars[i] the value of variable i (kNumVars entries, bools 0/1).
// The frame reserves kMaxFrameSlots * sizeof(S) bytes of stack (4 KiB for double, 144 KiB
// for the MPC's solvers::Jet<7>: 36 doubles) but touches only frame_size slots. One frame size on purpose: splitting
// into a small and a large frame measured 2x slower for Dual<N> (GCC 12 inlines worse).
template <class S, class Observer = NoObserver>
S Execute(const Program& program, const S* vars, Observer&& observer = {}) {
  S frame[kMaxFrameSlots];  // only frame_size slots are touched
  const std::size_t num_inputs = program.inputs.size();
  for (std::size_t i = 0; i < num_inputs; ++i) frame[i] = vars[program.inputs[i]];
  for (std::size_t k = 0; k < program.constants.size(); ++k) {
    frame[num_inputs + k] = S(program.constants[k]);
  }
  const Instr* code = program.code.data();
  const std::size_t n = program.code.size();
  for (std::size_t pc = 0; pc < n; ++pc) {
    const Instr& in = code[pc];
    S r = ApplyOp<S>(in.op, frame[in.a], frame[in.b], frame[in.c], program.smooth_eps);
    observer(pc, frame[in.a], frame[in.b], frame[in.c], r);
    frame[in.dst] = r;
  }
  return frame[program.result];
}

}  // namespace ra::reward
