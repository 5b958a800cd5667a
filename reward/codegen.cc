#include "reward/codegen.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <map>
#include <tuple>
#include <unordered_map>

#include "reward/builtins.h"
#include "reward/diagnostic.h"
#include "reward/evaluator.h"
#include "reward/limits.h"

namespace ra::reward {
namespace {

// One SSA value: a step variable, a constant, or an instruction over earlier values.
struct Value {
  enum class Kind { kInput, kConst, kInstr } kind;
  Op op = Op::kAdd;
  int a = -1, b = -1, c = -1;
  double constant = 0;
  int var = -1;
  Span span;
};

Op BinaryOp(Tok t) {
  switch (t) {
    case Tok::kPlus: return Op::kAdd;
    case Tok::kMinus: return Op::kSub;
    case Tok::kStar: return Op::kMul;
    case Tok::kSlash: return Op::kDiv;
    case Tok::kCaret: return Op::kPow;
    case Tok::kLt: return Op::kLt;
    case Tok::kLe: return Op::kLe;
    case Tok::kGt: return Op::kGt;
    case Tok::kGe: return Op::kGe;
    case Tok::kEq: return Op::kEq;
    case Tok::kNe: return Op::kNe;
    case Tok::kAndAnd: return Op::kAnd;
    case Tok::kOrOr: return Op::kOr;
    default: return Op::kAdd;  // the parser makes no other binary node
  }
}

class Builder {
 public:
  Builder(const CheckedSpec& spec, const LowerOptions& options)
      : spec_(spec), options_(options), let_values_(spec.spec.lets.size(), -1) {}

  Result<Program> Run() {
    // Lets are lowered in source order (not on first use), so recursion depth stays
    // bounded by one expression's depth; unused ones are removed as dead code.
    for (const Statement& st : spec_.spec.statements) {
      if (st.kind != Statement::Kind::kLet) continue;
      const auto index = static_cast<std::size_t>(st.index);
      let_values_[index] = Emit(spec_.spec.lets[index].expr);
    }
    const int result = Emit(spec_.spec.final_expr);
    return Assemble(result);
  }

 private:
  const Node& NodeAt(int i) const { return spec_.spec.nodes[static_cast<std::size_t>(i)]; }
  const Value& V(int id) const { return values_[static_cast<std::size_t>(id)]; }
  bool IsConst(int id) const { return id >= 0 && V(id).kind == Value::Kind::kConst; }

  int Add(Value v) {
    values_.push_back(v);
    return static_cast<int>(values_.size()) - 1;
  }

  int Input(int var) {
    if (auto fixed = options_.fixed[static_cast<std::size_t>(var)]) return Const(*fixed);
    auto [it, inserted] = inputs_.try_emplace(var, -1);
    if (inserted) it->second = Add({Value::Kind::kInput, Op::kAdd, -1, -1, -1, 0, var, {}});
    return it->second;
  }

  int Const(double k) {
    auto [it, inserted] = consts_.try_emplace(std::bit_cast<std::uint64_t>(k), -1);
    if (inserted) it->second = Add({Value::Kind::kConst, Op::kAdd, -1, -1, -1, k, -1, {}});
    return it->second;
  }

  // Algebraic shortcuts that are exact for every input (no change of NaN behaviour).
  std::optional<int> Simplify(Op op, int a, int b, int c) const {
    if (op == Op::kSelect) {
      if (IsConst(a)) return V(a).constant != 0 ? b : c;
      if (b == c) return b;
    }
    if ((op == Op::kAnd || op == Op::kOr) && (IsConst(a) || IsConst(b))) {
      const int k = IsConst(a) ? a : b, other = IsConst(a) ? b : a;
      const bool truth = V(k).constant != 0;
      if (op == Op::kAnd) return truth ? other : k;  // true && x = x; false && x = false
      return truth ? k : other;                      // true || x = true; false || x = x
    }
    if (op == Op::kNot && V(a).kind == Value::Kind::kInstr && V(a).op == Op::kNot) {
      return V(a).a;
    }
    return std::nullopt;
  }

  int Make(Op op, int a, int b, int c, Span span) {
    if (auto s = Simplify(op, a, b, c)) return *s;
    const int arity = OpArity(op);
    const bool all_const = IsConst(a) && (arity < 2 || IsConst(b)) && (arity < 3 || IsConst(c));
    if (all_const) {
      const double ka = V(a).constant;
      const double kb = arity >= 2 ? V(b).constant : 0.0;
      const double kc = arity >= 3 ? V(c).constant : 0.0;
      const double r = ApplyOp<double>(op, ka, kb, kc, options_.smooth_eps);
      // A non-finite result stays an instruction, so the audit can point at it.
      if (std::isfinite(r)) return Const(r);
    }
    const auto key = std::make_tuple(op, a, b, c);
    if (auto it = cse_.find(key); it != cse_.end()) return it->second;
    const int id = Add({Value::Kind::kInstr, op, a, b, c, 0, -1, span});
    cse_.emplace(key, id);
    return id;
  }

  int Emit(int node) {
    const Node& n = NodeAt(node);
    switch (n.kind) {
      case NodeKind::kNumber: return Const(n.number);
      case NodeKind::kName: return EmitName(node);
      case NodeKind::kUnary: {
        const int x = Emit(n.children[0]);
        return Make(n.op == Tok::kBang ? Op::kNot : Op::kNeg, x, -1, -1, n.span);
      }
      case NodeKind::kBinary: {
        const int x = Emit(n.children[0]);
        const int y = Emit(n.children[1]);
        if (n.op == Tok::kCaret && IsConst(y) && V(y).constant == 2.0) {
          return Make(Op::kSqr, x, -1, -1, n.span);  // x^2: exact, and tight on intervals
        }
        return Make(BinaryOp(n.op), x, y, -1, n.span);
      }
      case NodeKind::kTernary: {
        const int cond = Emit(n.children[0]);
        const int yes = Emit(n.children[1]);
        const int no = Emit(n.children[2]);
        return Make(Op::kSelect, cond, yes, no, n.span);
      }
      case NodeKind::kCall: return EmitCall(node);
    }
    return Const(0);
  }

  int EmitName(int node) {
    const Binding& b = spec_.bindings[static_cast<std::size_t>(node)];
    switch (b.kind) {
      case Binding::Kind::kVar: return Input(b.index);
      case Binding::Kind::kParam: return Const(spec_.params[static_cast<std::size_t>(b.index)].value);
      case Binding::Kind::kLet: return let_values_[static_cast<std::size_t>(b.index)];
      default: return Const(0);  // the checker resolved every name
    }
  }

  int EmitCall(int node) {
    const Node& n = NodeAt(node);
    const Binding& b = spec_.bindings[static_cast<std::size_t>(node)];
    const Builtin& fn = Builtins()[static_cast<std::size_t>(b.index)];
    int args[3] = {-1, -1, -1};
    for (std::size_t k = 0; k < n.children.size() && k < 3; ++k) args[k] = Emit(n.children[k]);
    if (fn.op == Op::kPow && IsConst(args[1]) && V(args[1]).constant == 2.0) {
      return Make(Op::kSqr, args[0], -1, -1, n.span);
    }
    const Op op = options_.smooth ? SmoothedOp(fn.op) : fn.op;
    return Make(op, args[0], args[1], args[2], n.span);
  }

  std::vector<bool> Live(int result) const {
    std::vector<bool> live(values_.size(), false);
    live[static_cast<std::size_t>(result)] = true;
    for (std::size_t i = values_.size(); i-- > 0;) {
      if (!live[i] || values_[i].kind != Value::Kind::kInstr) continue;
      for (int operand : {values_[i].a, values_[i].b, values_[i].c}) {
        if (operand >= 0) live[static_cast<std::size_t>(operand)] = true;
      }
    }
    return live;
  }

  Result<Program> Assemble(int result) {
    const std::vector<bool> live = Live(result);
    Program p;
    p.smooth_eps = options_.smooth_eps;
    std::vector<int> slot(values_.size(), -1);
    for (const auto& [var, id] : inputs_) {  // std::map: ordered by variable index
      if (!live[static_cast<std::size_t>(id)]) continue;
      slot[static_cast<std::size_t>(id)] = static_cast<int>(p.inputs.size());
      p.inputs.push_back(static_cast<std::uint8_t>(var));
      p.used |= VarBit(static_cast<Var>(var));
    }
    for (std::size_t i = 0; i < values_.size(); ++i) {
      if (live[i] && values_[i].kind == Value::Kind::kConst) p.constants.push_back(values_[i].constant);
    }
    int next = static_cast<int>(p.inputs.size());
    for (std::size_t i = 0; i < values_.size(); ++i) {
      if (live[i] && values_[i].kind == Value::Kind::kConst) slot[i] = next++;
    }
    // Last reader of each instruction value, so its register can be reused after it.
    std::vector<std::size_t> last_use(values_.size(), 0);
    for (std::size_t i = 0; i < values_.size(); ++i) {
      if (!live[i] || values_[i].kind != Value::Kind::kInstr) continue;
      for (int operand : {values_[i].a, values_[i].b, values_[i].c}) {
        if (operand >= 0) last_use[static_cast<std::size_t>(operand)] = i;
      }
    }
    last_use[static_cast<std::size_t>(result)] = values_.size();  // lives to the end
    std::vector<int> free_slots;
    int frame = next;
    for (std::size_t i = 0; i < values_.size(); ++i) {
      const Value& v = values_[i];
      if (!live[i] || v.kind != Value::Kind::kInstr) continue;
      Instr in{v.op, 0, 0, 0, 0};
      std::uint16_t* operand_slots[3] = {&in.a, &in.b, &in.c};
      const int operands[3] = {v.a, v.b, v.c};
      for (int k = 0; k < 3; ++k) {
        if (operands[k] < 0) continue;
        const auto o = static_cast<std::size_t>(operands[k]);
        *operand_slots[k] = static_cast<std::uint16_t>(slot[o]);
        const bool dies_here = values_[o].kind == Value::Kind::kInstr && last_use[o] == i;
        const bool repeated = (k > 0 && operands[k] == operands[0]) ||
                              (k > 1 && operands[k] == operands[1]);
        if (dies_here && !repeated) free_slots.push_back(slot[o]);
      }
      int dst;
      if (!free_slots.empty()) {
        dst = free_slots.back();
        free_slots.pop_back();
      } else {
        dst = frame++;
      }
      if (frame > kMaxFrameSlots) {
        return SpanError("program_too_large",
                         "expected a program needing at most " + std::to_string(kMaxFrameSlots) +
                             " registers, found more (too many lets live at once)",
                         v.span, ErrorKind::kLimit);
      }
      slot[i] = dst;
      in.dst = static_cast<std::uint16_t>(dst);
      p.code.push_back(in);
      p.spans.push_back(v.span);
    }
    if (frame > kMaxFrameSlots) {
      return SpanError("program_too_large",
                       "expected a program needing at most " + std::to_string(kMaxFrameSlots) +
                           " registers, found " + std::to_string(frame),
                       Span{1, 1}, ErrorKind::kLimit);
    }
    p.frame_size = std::max(frame, 1);
    p.result = static_cast<std::uint16_t>(slot[static_cast<std::size_t>(result)]);
    return p;
  }

  const CheckedSpec& spec_;
  const LowerOptions& options_;
  std::vector<Value> values_;
  std::vector<int> let_values_;
  std::map<int, int> inputs_;                            // var -> value id
  std::unordered_map<std::uint64_t, int> consts_;        // bit pattern -> value id
  std::map<std::tuple<Op, int, int, int>, int> cse_;     // instruction -> value id
};

}  // namespace

Result<Program> Lower(const CheckedSpec& spec, const LowerOptions& options) {
  return Builder(spec, options).Run();
}

}  // namespace ra::reward
