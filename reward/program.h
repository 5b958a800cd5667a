// The compiled form of a reward: straight-line three-address code over one frame of
// registers. Frame layout: [inputs | constants | temporaries]. Inputs are the step
// variables the program reads, constants include folded parameters; temporaries are
// reused once their value is dead. `?:` is a branch-free select (both arms are
// evaluated), which keeps one code path for every scalar type, intervals included.
#pragma once

#include <cstdint>
#include <string_view>
#include <vector>

#include "common/error.h"
#include "reward/step_vars.h"

namespace ra::reward {

enum class Op : std::uint8_t {
  // arithmetic
  kNeg, kAdd, kSub, kMul, kDiv, kPow, kSqr,
  // comparisons and logic (bools are 0/1)
  kLt, kLe, kGt, kGe, kEq, kNe, kNot, kAnd, kOr, kSelect,
  // functions
  kAbs, kSqrt, kExp, kLog, kSin, kCos, kTan, kTanh, kAtan, kAtan2, kMin, kMax, kClamp,
  kSign, kHypot,
  // smoothed forms used by the in-lane (MPC) program; epsilon is Program::smooth_eps
  kSmoothAbs, kSmoothMin, kSmoothMax, kSmoothClamp, kSmoothSign,
};

int OpArity(Op op);
std::string_view OpName(Op op);

struct Instr {
  Op op;
  std::uint16_t dst;      // frame slot written
  std::uint16_t a, b, c;  // frame slots read (unused ones are 0 and never read)
};

struct Program {
  std::vector<std::uint8_t> inputs;  // frame slot i <- variable inputs[i]
  std::vector<double> constants;     // frame slot inputs.size() + k <- constants[k]
  std::vector<Instr> code;
  std::vector<Span> spans;           // source position of each instruction
  std::uint16_t result = 0;          // slot holding the reward after the code ran
  int frame_size = 1;                // slots used; <= kMaxFrameSlots
  double smooth_eps = 0;             // epsilon of the kSmooth* ops
  VarMask used = 0;                  // bit per variable in `inputs`
};

}  // namespace ra::reward
