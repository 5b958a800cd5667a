#include "reward/audit.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <set>

#include "reward/checker.h"
#include "reward/codegen.h"
#include "reward/diagnostic.h"

namespace ra::reward {
namespace {

std::string Range(const Interval& r) {
  // Appending (not "[" + string) sidesteps a GCC 12 -Wrestrict false positive.
  std::string out = "[";
  out += FormatShort(r.lo);
  out += ", ";
  out += FormatShort(r.hi);
  out += "]";
  return out;
}

// Tolerance for comparing bounds: outward rounding moves them by a few ulps, which must
// not turn a tie (e.g. both sides reaching 0) into a warning.
double Tolerance(double a, double b) {
  const double scale = std::max({1.0, std::isfinite(a) ? std::abs(a) : 0.0,
                                 std::isfinite(b) ? std::abs(b) : 0.0});
  return 1e-9 * scale;
}

Status ValidateBox(const AuditBox& b) {
  const auto positive = [](double x) { return std::isfinite(x) && x > 0; };
  if (!positive(b.v) || !positive(b.lf) || !positive(b.lr) || !positive(b.dt) ||
      !positive(b.w) || !(b.kappa_max >= 0) || !std::isfinite(b.kappa_max) ||
      !(b.ddelta_max >= 0) || !std::isfinite(b.ddelta_max) || b.max_steps < 1) {
    return MakeError(ErrorKind::kInvalidArgument, "invalid_box",
                     "expected positive finite v, lf, lr, dt, w, non-negative kappa_max and "
                     "ddelta_max, and max_steps >= 1");
  }
  if (!(b.delta_max > 0 && b.delta_max < std::numbers::pi / 2)) {
    return MakeError(ErrorKind::kInvalidArgument, "invalid_box",
                     "expected delta_max in (0, pi/2), found " + FormatNumber(b.delta_max));
  }
  return {};
}

// Records, per instruction, where a finite input produced a non-finite or undefined
// result: the origin of a blow-up, not every place it propagates to.
struct NonFiniteObserver {
  const Program* program;
  std::map<std::size_t, std::string>* found;  // pc -> message

  void operator()(std::size_t pc, const Interval& a, const Interval& b, const Interval& c,
                  const Interval& r) const {
    if (r.IsFinite() || found->count(pc)) return;
    const Instr& in = program->code[pc];
    const int arity = OpArity(in.op);
    if (!a.IsFinite() || (arity >= 2 && !b.IsFinite()) || (arity >= 3 && !c.IsFinite())) return;
    std::string msg;
    switch (in.op) {
      case Op::kDiv:
        msg = "division can blow up: the divisor ranges over " + Range(b) + ", which contains 0";
        break;
      case Op::kLog: msg = "log of a value that can be <= 0 (argument in " + Range(a) + ")"; break;
      case Op::kSqrt: msg = "sqrt of a value that can be negative (argument in " + Range(a) + ")"; break;
      case Op::kTan: msg = "tan has a pole inside its argument range " + Range(a); break;
      case Op::kPow:
        msg = "power can be undefined or infinite (base in " + Range(a) + ", exponent in " +
              Range(b) + ")";
        break;
      default:
        msg = std::string(OpName(in.op)) + " can produce a non-finite value over the state box";
    }
    (*found)[pc] = msg;
  }
};

struct BranchResult {
  Interval range;
  VarMask used = 0;
};

// Evaluates the reward with off_track fixed (so the other arm of `off_track ? :` is
// folded away and cannot raise false non-finite alarms) over one or two boxes.
Result<BranchResult> EvaluateBranch(const CompiledReward& reward, const AuditBox& box,
                                    bool off_track, std::vector<AuditWarning>& warnings,
                                    std::set<std::pair<int, int>>& reported) {
  LowerOptions opts;
  opts.smooth_eps = reward.SmoothEpsilon();
  opts.fixed[static_cast<std::size_t>(Var::kOffTrack)] = off_track ? 1.0 : 0.0;
  RA_ASSIGN_OR_RETURN(auto program, Lower(reward.Checked(), opts));
  std::map<std::size_t, std::string> found;
  BranchResult out;
  out.used = program.used;
  bool first = true;
  for (int side : off_track ? std::vector<int>{+1, -1} : std::vector<int>{0}) {
    const auto vars = StateBox(box, side);
    const Interval r =
        Execute<Interval>(program, vars.data(), NonFiniteObserver{&program, &found});
    out.range = first ? r : Hull(out.range, r);
    first = false;
  }
  for (const auto& [pc, msg] : found) {
    const Span s = program.spans[pc];
    if (!reported.insert({s.line, s.col}).second) continue;
    warnings.push_back({"non-finite", msg + (off_track ? " (off track)" : " (in lane)"), s});
  }
  return out;
}

// Span of the first use of off_track (the condition a reader looks at), else the start of
// the final expression.
Span IncentiveSpan(const CheckedSpec& c) {
  for (std::size_t i = 0; i < c.spec.nodes.size(); ++i) {
    const Binding& b = c.bindings[i];
    if (b.kind == Binding::Kind::kVar && b.index == static_cast<int>(Var::kOffTrack)) {
      return c.spec.nodes[i].span;
    }
  }
  return c.spec.nodes[static_cast<std::size_t>(c.spec.final_expr)].start;
}

// Names the reward actually reaches: the final expression and, transitively, the lets it
// references (a let can only name earlier lets, so one backward pass suffices).
void UnusedDeclarations(const CheckedSpec& c, std::vector<AuditWarning>& warnings) {
  std::vector<bool> let_live(c.spec.lets.size(), false), param_live(c.spec.params.size(), false);
  const auto mark = [&](int root) {
    std::vector<int> stack{root};
    while (!stack.empty()) {
      const int n = stack.back();
      stack.pop_back();
      const Binding& b = c.bindings[static_cast<std::size_t>(n)];
      if (b.kind == Binding::Kind::kLet) let_live[static_cast<std::size_t>(b.index)] = true;
      if (b.kind == Binding::Kind::kParam) param_live[static_cast<std::size_t>(b.index)] = true;
      for (int child : c.spec.nodes[static_cast<std::size_t>(n)].children) stack.push_back(child);
    }
  };
  mark(c.spec.final_expr);
  for (std::size_t i = c.spec.lets.size(); i-- > 0;) {
    if (let_live[i]) mark(c.spec.lets[i].expr);
  }
  for (std::size_t i = 0; i < c.spec.params.size(); ++i) {
    if (param_live[i]) continue;
    const ParamDecl& p = c.spec.params[i];
    warnings.push_back({"unused-param",
                        "parameter '" + p.name + "' is declared but the reward never uses it",
                        p.name_span});
  }
  for (std::size_t i = 0; i < c.spec.lets.size(); ++i) {
    if (let_live[i]) continue;
    const LetDecl& l = c.spec.lets[i];
    warnings.push_back({"unused-let",
                        "let '" + l.name + "' is defined but the reward never uses it",
                        l.name_span});
  }
}

void IncentiveWarnings(const AuditReport& r, const CheckedSpec& c,
                       std::vector<AuditWarning>& warnings) {
  const Interval& in = r.in_lane;
  const Interval& off = r.off_track;
  const Span span = IncentiveSpan(c);
  // leaving-pays: leaving ends the episode with one off-track reward; staying earns at
  // least one more in-lane reward. If the off-track reward can exceed the lowest in-lane
  // reward, there are states where leaving beats staying one more step.
  if (off.lo > in.hi + Tolerance(off.lo, in.hi)) {
    warnings.push_back({"leaving-pays",
                        "leaving the lane always pays: the off-track reward (at least " +
                            FormatShort(off.lo) + ") beats every in-lane reward (at most " +
                            FormatShort(in.hi) + ")",
                        span});
  } else if (off.hi > in.lo + Tolerance(off.hi, in.lo)) {
    warnings.push_back({"leaving-pays",
                        "leaving the lane can pay: the off-track reward reaches " +
                            FormatShort(off.hi) + ", above the lowest in-lane reward " +
                            FormatShort(in.lo) +
                            ", so in some states ending the episode beats staying",
                        span});
  }
  // negative-living: if no in-lane step earns anything positive, a longer episode never
  // collects more, so the agent is paid to end it early.
  const Span start = c.spec.nodes[static_cast<std::size_t>(c.spec.final_expr)].start;
  if (in.hi < -Tolerance(in.hi, 0)) {
    warnings.push_back({"negative-living",
                        "every in-lane reward is negative (at most " + FormatShort(in.hi) +
                            "): each step survived costs, so ending the episode early pays",
                        start});
  } else if (in.hi <= Tolerance(in.hi, 0) && in.lo < -Tolerance(in.lo, 0)) {
    warnings.push_back({"negative-living",
                        "in-lane rewards are never positive (between " + FormatShort(in.lo) +
                            " and " + FormatShort(in.hi) +
                            "): surviving longer never pays, ending the episode early can",
                        start});
  }
  // constant-in-lane: the in-lane reward reads no continuous variable (or its range is a
  // point): it cannot tell good driving from bad, only staying from leaving.
  const VarMask continuous = r.in_lane_depends_on & ~VarBit(Var::kTruncated);
  if (in.IsFinite() && (continuous == 0 || in.IsPoint())) {
    std::string what = in.IsPoint() ? "constant (" + FormatShort(in.lo) + ")"
                                    : "constant except at truncation (" + Range(in) + ")";
    warnings.push_back({"constant-in-lane",
                        "the in-lane reward is " + what +
                            ": a sparse signal that only tells staying from leaving",
                        start});
  }
}

}  // namespace

std::array<Interval, kNumVars> StateBox(const AuditBox& box, int off_track_side) {
  constexpr double kPi = std::numbers::pi;
  std::array<Interval, kNumVars> x;
  const auto set = [&](Var v, Interval i) { x[static_cast<std::size_t>(v)] = i; };
  const double beta_max = std::atan(box.lr / (box.lf + box.lr) * std::tan(box.delta_max));
  const double reach = box.w + box.v * box.dt;
  if (off_track_side > 0) {
    set(Var::kD, {box.w, reach});
  } else if (off_track_side < 0) {
    set(Var::kD, {-reach, -box.w});
  } else {
    set(Var::kD, {-box.w, box.w});
  }
  set(Var::kPsi, {-kPi, kPi});
  set(Var::kV, Interval(box.v));
  set(Var::kVx, {box.v * std::cos(beta_max), box.v});
  set(Var::kVy, {-box.v * std::sin(beta_max), box.v * std::sin(beta_max)});
  set(Var::kDelta, {-box.delta_max, box.delta_max});
  set(Var::kDdelta, {-box.ddelta_max, box.ddelta_max});
  set(Var::kKappa, {-box.kappa_max, box.kappa_max});
  set(Var::kProgress, {0.0, box.v * box.dt});
  set(Var::kT, {0.0, static_cast<double>(box.max_steps)});
  for (int k = 0; k < 8; ++k) set(static_cast<Var>(static_cast<int>(Var::kLook1) + k), {-kPi, kPi});
  set(Var::kW, Interval(box.w));
  set(Var::kOffTrack, Interval(off_track_side != 0 ? 1.0 : 0.0));
  set(Var::kTruncated, {0.0, 1.0});
  return x;
}

Result<AuditReport> Audit(const CompiledReward& reward, const AuditBox& box) {
  RA_TRY(ValidateBox(box));
  AuditReport report;
  report.depends_on = reward.UsedVariables();
  std::set<std::pair<int, int>> reported;
  RA_ASSIGN_OR_RETURN(auto in, EvaluateBranch(reward, box, false, report.warnings, reported));
  RA_ASSIGN_OR_RETURN(auto off, EvaluateBranch(reward, box, true, report.warnings, reported));
  report.in_lane = in.range;
  report.off_track = off.range;
  report.in_lane_depends_on = in.used;
  report.range = Hull(in.range, off.range);
  const CheckedSpec& checked = reward.Checked();
  if (!report.range.IsFinite() && report.warnings.empty()) {
    report.warnings.push_back({"non-finite", "the reward can be non-finite over the state box",
                               checked.spec.nodes[static_cast<std::size_t>(checked.spec.final_expr)].start});
  }
  IncentiveWarnings(report, checked, report.warnings);
  UnusedDeclarations(checked, report.warnings);
  return report;
}

}  // namespace ra::reward
