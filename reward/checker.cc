#include "reward/checker.h"

#include <cmath>
#include <limits>
#include <map>
#include <string>

#include "reward/builtins.h"
#include "reward/diagnostic.h"
#include "reward/step_vars.h"

namespace ra::reward {
namespace {

std::string_view TypeName(Type t) { return t == Type::kNumber ? "number" : "bool"; }

std::string SpanText(Span s) { return std::to_string(s.line) + ":" + std::to_string(s.col); }

std::string OpText(Tok op) {
  std::string s(TokSpelling(op));
  return s;
}

class Checker {
 public:
  explicit Checker(Spec spec) {
    out_.spec = std::move(spec);
    out_.node_types.assign(out_.spec.nodes.size(), Type::kNumber);
    out_.bindings.assign(out_.spec.nodes.size(), Binding{});
    out_.let_types.assign(out_.spec.lets.size(), Type::kNumber);
  }

  Result<CheckedSpec> Run(const ParamOverrides& overrides) {
    const Spec& spec = out_.spec;
    for (const Statement& st : spec.statements) {
      const Span name_span = st.kind == Statement::Kind::kParam
                                 ? spec.params[static_cast<std::size_t>(st.index)].name_span
                                 : spec.lets[static_cast<std::size_t>(st.index)].name_span;
      const std::string& name = st.kind == Statement::Kind::kParam
                                    ? spec.params[static_cast<std::size_t>(st.index)].name
                                    : spec.lets[static_cast<std::size_t>(st.index)].name;
      declared_.emplace(name, name_span);  // first declaration wins
    }
    for (const Statement& st : spec.statements) {
      Status s = st.kind == Statement::Kind::kParam ? CheckParam(st.index) : CheckLet(st.index);
      RA_TRY(s);
    }
    RA_ASSIGN_OR_RETURN(auto final_type, CheckExpr(spec.final_expr));
    if (final_type != Type::kNumber) {
      return SpanError("type_mismatch",
                       "expected the final expression to be a number (the reward), found bool",
                       Node(spec.final_expr).start);
    }
    RA_TRY(ApplyOverrides(overrides));
    return std::move(out_);
  }

 private:
  struct Symbol {
    Binding::Kind kind;
    int index;
    Span span;
  };

  const ra::reward::Node& Node(int i) const { return out_.spec.nodes[static_cast<std::size_t>(i)]; }

  Status CheckNewName(const std::string& name, Span span) {
    if (VarFromName(name)) {
      return SpanError("duplicate_name",
                       "expected a new name, found '" + name + "', which is a step variable",
                       span);
    }
    if (FindBuiltin(name)) {
      return SpanError("duplicate_name",
                       "expected a new name, found '" + name + "', which is a built-in function",
                       span);
    }
    if (auto it = symbols_.find(name); it != symbols_.end()) {
      return SpanError("duplicate_name",
                       "expected a new name, found '" + name + "', already declared at " +
                           SpanText(it->second.span),
                       span);
    }
    return {};
  }

  Status CheckParam(int index) {
    const ParamDecl& p = out_.spec.params[static_cast<std::size_t>(index)];
    if (Status s = CheckNewName(p.name, p.name_span); !s) return s;
    ParamInfo info{p.name, p.value, -std::numeric_limits<double>::infinity(),
                   std::numeric_limits<double>::infinity(), p.has_range, p.name_span};
    if (p.has_range) {
      if (p.lo > p.hi) {
        return SpanError("invalid_range",
                         "expected a range [lo, hi] with lo <= hi, found [" +
                             FormatNumber(p.lo) + ", " + FormatNumber(p.hi) + "]",
                         p.range_span);
      }
      info.lo = p.lo;
      info.hi = p.hi;
      if (p.value < p.lo || p.value > p.hi) {
        return SpanError("param_out_of_range",
                         "expected the value of '" + p.name + "' inside its range [" +
                             FormatNumber(p.lo) + ", " + FormatNumber(p.hi) + "], found " +
                             FormatNumber(p.value),
                         p.value_span);
      }
    }
    out_.params.push_back(std::move(info));
    symbols_[p.name] = {Binding::Kind::kParam, index, p.name_span};
    return {};
  }

  Status CheckLet(int index) {
    const LetDecl& l = out_.spec.lets[static_cast<std::size_t>(index)];
    if (Status s = CheckNewName(l.name, l.name_span); !s) return s;
    RA_ASSIGN_OR_RETURN(auto t, CheckExpr(l.expr));
    out_.let_types[static_cast<std::size_t>(index)] = t;
    symbols_[l.name] = {Binding::Kind::kLet, index, l.name_span};
    return {};
  }

  Status ApplyOverrides(const ParamOverrides& overrides) {
    for (const auto& [name, value] : overrides) {
      ParamInfo* target = nullptr;
      std::vector<std::string_view> names;
      for (ParamInfo& p : out_.params) {
        names.push_back(p.name);
        if (p.name == name) target = &p;
      }
      if (target == nullptr) {
        std::string msg = "expected the name of a declared parameter, found '" + name + "'";
        if (auto near = ClosestName(name, names); !near.empty()) {
          msg += " — did you mean '" + near + "'?";
        }
        Error e{ErrorKind::kInvalidArgument, "unknown_param", msg, {}, name};
        return std::unexpected(std::move(e));
      }
      if (!std::isfinite(value) || value < target->lo || value > target->hi) {
        Error e{ErrorKind::kInvalidArgument, "param_out_of_range",
                "expected an override of '" + name + "' inside its range [" +
                    FormatNumber(target->lo) + ", " + FormatNumber(target->hi) + "], found " +
                    FormatNumber(value),
                target->span, name};
        return std::unexpected(std::move(e));
      }
      target->value = value;
    }
    return {};
  }

  Status Expect(int node, Type want, const std::string& role) {
    RA_ASSIGN_OR_RETURN(auto t, CheckExpr(node));
    if (t != want) {
      return SpanError("type_mismatch",
                       "expected a " + std::string(TypeName(want)) + " " + role + ", found " +
                           std::string(TypeName(t)),
                       Node(node).start);
    }
    return {};
  }

  Result<Type> CheckExpr(int i) {
    auto t = CheckNode(i);
    if (t) out_.node_types[static_cast<std::size_t>(i)] = *t;
    return t;
  }

  Result<Type> CheckNode(int i) {
    const ra::reward::Node& n = Node(i);
    switch (n.kind) {
      case NodeKind::kNumber: return Type::kNumber;
      case NodeKind::kName: return CheckName(i);
      case NodeKind::kCall: return CheckCall(i);
      case NodeKind::kUnary: {
        const bool is_not = n.op == Tok::kBang;
        const Type want = is_not ? Type::kBool : Type::kNumber;
        RA_TRY(Expect(n.children[0], want, "after unary " + OpText(n.op)));
        return want;
      }
      case NodeKind::kBinary: return CheckBinary(n);
      case NodeKind::kTernary: {
        RA_TRY(Expect(n.children[0], Type::kBool, "as the condition of '?:'"));
        RA_TRY(Expect(n.children[1], Type::kNumber, "after '?' (both arms of '?:' are numbers)"));
        RA_TRY(Expect(n.children[2], Type::kNumber, "after ':' (both arms of '?:' are numbers)"));
        return Type::kNumber;
      }
    }
    return Type::kNumber;
  }

  Result<Type> CheckBinary(const ra::reward::Node& n) {
    const std::string op = OpText(n.op);
    switch (n.op) {
      case Tok::kAndAnd:
      case Tok::kOrOr:
        for (int k = 0; k < 2; ++k) {
          RA_TRY(Expect(n.children[static_cast<std::size_t>(k)], Type::kBool,
                        (k == 0 ? "left of " : "right of ") + op));
        }
        return Type::kBool;
      case Tok::kEq:
      case Tok::kNe: {
        auto lhs = CheckExpr(n.children[0]);
        if (!lhs) return lhs;
        auto rhs = CheckExpr(n.children[1]);
        if (!rhs) return rhs;
        if (*lhs != *rhs) {
          return SpanError("type_mismatch",
                           "expected " + op + " to compare two values of one type, found " +
                               std::string(TypeName(*lhs)) + " and " +
                               std::string(TypeName(*rhs)),
                           n.span);
        }
        return Type::kBool;
      }
      default: {
        const bool comparison = n.op == Tok::kLt || n.op == Tok::kLe || n.op == Tok::kGt ||
                                n.op == Tok::kGe;
        for (int k = 0; k < 2; ++k) {
          RA_TRY(Expect(n.children[static_cast<std::size_t>(k)], Type::kNumber,
                        (k == 0 ? "left of " : "right of ") + op));
        }
        return comparison ? Type::kBool : Type::kNumber;
      }
    }
  }

  std::vector<std::string_view> ValueNames() const {
    std::vector<std::string_view> names(kVarNames.begin(), kVarNames.end());
    for (const auto& [name, sym] : symbols_) names.push_back(name);
    return names;
  }

  Result<Type> CheckName(int i) {
    const ra::reward::Node& n = Node(i);
    Binding& b = out_.bindings[static_cast<std::size_t>(i)];
    if (auto var = VarFromName(n.name)) {
      b = {Binding::Kind::kVar, static_cast<int>(*var)};
      return IsBoolVar(*var) ? Type::kBool : Type::kNumber;
    }
    if (auto it = symbols_.find(n.name); it != symbols_.end()) {
      b = {it->second.kind, it->second.index};
      if (it->second.kind == Binding::Kind::kParam) return Type::kNumber;
      return out_.let_types[static_cast<std::size_t>(it->second.index)];
    }
    if (auto fn = FindBuiltin(n.name)) {
      return SpanError("not_a_value",
                       "expected a value, found the function '" + n.name + "' (call it as " +
                           std::string(fn->signature) + ")",
                       n.span);
    }
    if (auto it = declared_.find(n.name); it != declared_.end()) {
      return SpanError("use_before_definition",
                       "expected '" + n.name + "' to be defined before this use, found its " +
                           "definition later, at " + SpanText(it->second),
                       n.span);
    }
    std::string msg = "unknown variable '" + n.name + "'";
    if (auto near = ClosestName(n.name, ValueNames()); !near.empty()) {
      msg += " — did you mean '" + near + "'?";
    } else {
      msg += " (expected a step variable, a parameter or a let)";
    }
    return SpanError("unknown_identifier", msg, n.span);
  }

  Result<Type> CheckCall(int i) {
    const ra::reward::Node& n = Node(i);
    auto fn = FindBuiltin(n.name);
    if (!fn) {
      if (VarFromName(n.name) || symbols_.count(n.name) || declared_.count(n.name)) {
        return SpanError("not_a_function",
                         "expected a function before '(', found '" + n.name +
                             "', which is not a function",
                         n.span);
      }
      std::vector<std::string_view> names;
      for (const Builtin& b : Builtins()) names.push_back(b.name);
      std::string msg = "unknown function '" + n.name + "'";
      if (auto near = ClosestName(n.name, names); !near.empty()) {
        msg += " — did you mean '" + near + "'?";
      } else {
        msg += " (expected one of the built-in functions, see docs/dsl.md)";
      }
      return SpanError("unknown_identifier", msg, n.span);
    }
    const int found = static_cast<int>(n.children.size());
    if (found != fn->arity) {
      return SpanError("wrong_arity",
                       "expected " + std::to_string(fn->arity) + " argument" +
                           (fn->arity == 1 ? "" : "s") + " for " + std::string(fn->signature) +
                           ", found " + std::to_string(found),
                       n.span);
    }
    int builtin_index = 0;
    while (Builtins()[static_cast<std::size_t>(builtin_index)].name != fn->name) ++builtin_index;
    out_.bindings[static_cast<std::size_t>(i)] = {Binding::Kind::kFunction, builtin_index};
    for (std::size_t k = 0; k < n.children.size(); ++k) {
      RA_TRY(Expect(n.children[k], Type::kNumber, "as argument " + std::to_string(k + 1) + " of " + n.name + "()"));
    }
    return Type::kNumber;
  }

  CheckedSpec out_;
  std::map<std::string, Symbol, std::less<>> symbols_;  // defined so far
  std::map<std::string, Span, std::less<>> declared_;   // declared anywhere
};

}  // namespace

Result<CheckedSpec> Check(Spec spec, const ParamOverrides& overrides) {
  return Checker(std::move(spec)).Run(overrides);
}

}  // namespace ra::reward
