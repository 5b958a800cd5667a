#include "reward/batch_evaluator.h"

#include <algorithm>
#include <cmath>
#include <cstddef>

#include "reward/dsl_trig.h"
#include "reward/evaluator.h"
#include "reward/limits.h"

namespace ra::reward {
namespace {

using Lanes = double[kBatchLanes];

// Whether every lane is where the DSL's cos and sin are the polynomial (reward/dsl_trig.h):
// the branch-free loop then gives each lane the bits of Ops<double>.
bool AllSmall(const double* a, int m) {
  bool small = true;
  for (int l = 0; l < m; ++l) small &= std::abs(a[l]) <= kTrigPolyLimit;
  return small;
}

// One instruction over m lanes. The common operations get their own loops (which the
// compiler vectorises: plain IEEE operations, identical per lane); the rest go through
// ApplyOp, the scalar evaluator's own definition.
void Apply(const Instr& in, Lanes* frame, int m, double eps) {
  double* dst = frame[in.dst];
  const double* a = frame[in.a];
  const double* b = frame[in.b];
  const double* c = frame[in.c];
  using O = Ops<double>;
  switch (in.op) {
    case Op::kNeg:
      for (int l = 0; l < m; ++l) dst[l] = -a[l];
      return;
    case Op::kAdd:
      for (int l = 0; l < m; ++l) dst[l] = a[l] + b[l];
      return;
    case Op::kSub:
      for (int l = 0; l < m; ++l) dst[l] = a[l] - b[l];
      return;
    case Op::kMul:
      for (int l = 0; l < m; ++l) dst[l] = a[l] * b[l];
      return;
    case Op::kDiv:
      for (int l = 0; l < m; ++l) dst[l] = a[l] / b[l];
      return;
    case Op::kSqr:
      for (int l = 0; l < m; ++l) dst[l] = a[l] * a[l];
      return;
    case Op::kAbs:
      for (int l = 0; l < m; ++l) dst[l] = O::Abs(a[l]);
      return;
    case Op::kSelect:
      for (int l = 0; l < m; ++l) dst[l] = a[l] != 0 ? b[l] : c[l];
      return;
    // Comparisons, logic, min/max/clamp and sign: the scalar definitions, one loop each
    // (through ApplyOp's switch per lane they were a tenth of a clipped reward's batch).
    case Op::kLt:
      for (int l = 0; l < m; ++l) dst[l] = O::Lt(a[l], b[l]);
      return;
    case Op::kLe:
      for (int l = 0; l < m; ++l) dst[l] = O::Le(a[l], b[l]);
      return;
    case Op::kGt:
      for (int l = 0; l < m; ++l) dst[l] = O::Lt(b[l], a[l]);
      return;
    case Op::kGe:
      for (int l = 0; l < m; ++l) dst[l] = O::Le(b[l], a[l]);
      return;
    case Op::kEq:
      for (int l = 0; l < m; ++l) dst[l] = O::Eq(a[l], b[l]);
      return;
    case Op::kNe:
      for (int l = 0; l < m; ++l) dst[l] = O::Not(O::Eq(a[l], b[l]));
      return;
    case Op::kNot:
      for (int l = 0; l < m; ++l) dst[l] = O::Not(a[l]);
      return;
    case Op::kAnd:
      for (int l = 0; l < m; ++l) dst[l] = O::And(a[l], b[l]);
      return;
    case Op::kOr:
      for (int l = 0; l < m; ++l) dst[l] = O::Or(a[l], b[l]);
      return;
    case Op::kMin:
      for (int l = 0; l < m; ++l) dst[l] = O::Min(a[l], b[l]);
      return;
    case Op::kMax:
      for (int l = 0; l < m; ++l) dst[l] = O::Max(a[l], b[l]);
      return;
    case Op::kClamp:
      for (int l = 0; l < m; ++l) dst[l] = O::Min(O::Max(a[l], b[l]), c[l]);
      return;
    case Op::kSign:
      for (int l = 0; l < m; ++l) dst[l] = O::Sign(a[l]);
      return;
    case Op::kCos:
      if (AllSmall(a, m)) {
        for (int l = 0; l < m; ++l) dst[l] = PolyCos(a[l]);
      } else {
        for (int l = 0; l < m; ++l) dst[l] = O::Cos(a[l]);
      }
      return;
    case Op::kSin:
      if (AllSmall(a, m)) {
        for (int l = 0; l < m; ++l) dst[l] = PolySin(a[l]);
      } else {
        for (int l = 0; l < m; ++l) dst[l] = O::Sin(a[l]);
      }
      return;
    default: {
      // Operands are read before the lane's result is written, as in Execute.
      for (int l = 0; l < m; ++l) dst[l] = ApplyOp<double>(in.op, a[l], b[l], c[l], eps);
      return;
    }
  }
}

}  // namespace

void ExecuteBatch(const Program& program, const StepVars* vars, int n, double* out) {
  Lanes frame[kMaxFrameSlots];  // only frame_size slots are touched
  const std::size_t num_inputs = program.inputs.size();
  const Instr* code = program.code.data();
  const std::size_t size = program.code.size();
  for (int base = 0; base < n; base += kBatchLanes) {
    const int m = std::min(kBatchLanes, n - base);
    const StepVars* v = vars + base;
    for (std::size_t i = 0; i < num_inputs; ++i) {
      for (int l = 0; l < m; ++l) frame[i][l] = v[l].values[program.inputs[i]];
    }
    for (std::size_t k = 0; k < program.constants.size(); ++k) {
      for (int l = 0; l < m; ++l) frame[num_inputs + k][l] = program.constants[k];
    }
    for (std::size_t pc = 0; pc < size; ++pc) Apply(code[pc], frame, m, program.smooth_eps);
    for (int l = 0; l < m; ++l) out[base + l] = frame[program.result][l];
  }
}

}  // namespace ra::reward
