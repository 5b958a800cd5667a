#include "reward/parser.h"

#include <string>

#include "reward/diagnostic.h"
#include "reward/limits.h"

namespace ra::reward {
namespace {

class Parser {
 public:
  explicit Parser(const std::vector<Token>& tokens) : toks_(tokens) {}

  // spec := statement* expr ';'? END
  Result<Spec> ParseSpec() {
    if (Peek().kind == Tok::kEnd) {
      return SpanError("empty_spec",
                       "expected a reward expression, found an empty spec (only whitespace "
                       "and comments)",
                       Peek().span);
    }
    while (Peek().kind == Tok::kParam || Peek().kind == Tok::kLet) {
      Status st = Peek().kind == Tok::kParam ? ParseParam() : ParseLet();
      RA_TRY(st);
    }
    if (Peek().kind == Tok::kEnd) {
      return SpanError("missing_expression",
                       "expected the final reward expression after the last statement, "
                       "found end of input",
                       Peek().span);
    }
    RA_ASSIGN_OR_RETURN(auto root, ParseRootExpr());
    spec_.final_expr = root;
    if (Peek().kind == Tok::kSemicolon) Take();  // a trailing ';' is tolerated
    if (Peek().kind != Tok::kEnd) {
      std::string hint;
      if (Peek().kind == Tok::kParam || Peek().kind == Tok::kLet) {
        hint = " (statements must come before the final expression)";
      }
      return SpanError("trailing_input",
                       "expected end of input after the final expression, found " +
                           DescribeToken(Peek()) + hint,
                       Peek().span);
    }
    return std::move(spec_);
  }

 private:
  const Token& Peek() const { return toks_[pos_]; }
  const Token& Take() {
    const Token& t = toks_[pos_];
    if (t.kind != Tok::kEnd) ++pos_;
    return t;
  }

  Result<Token> Expect(Tok kind, std::string_view context) {
    if (Peek().kind != kind) {
      return SpanError("unexpected_token",
                       "expected " + std::string(TokSpelling(kind)) + " " +
                           std::string(context) + ", found " + DescribeToken(Peek()),
                       Peek().span);
    }
    return Take();
  }

  // param := 'param' IDENT '=' signed_number ('in' '[' signed_number ',' signed_number ']')? ';'
  Status ParseParam() {
    Take();  // 'param'
    ParamDecl p;
    RA_ASSIGN_OR_RETURN(auto name, Expect(Tok::kIdent, "after 'param'"));
    p.name = std::string(name.text);
    p.name_span = name.span;
    RA_TRY(Expect(Tok::kAssign, "after the parameter name"));
    p.value_span = Peek().span;
    RA_ASSIGN_OR_RETURN(auto value, ParseSignedNumber("as the value of parameter '" + p.name + "'"));
    p.value = value;
    if (Peek().kind == Tok::kIn) {
      Take();
      p.range_span = Peek().span;
      RA_TRY(Expect(Tok::kLBracket, "to open the range after 'in'"));
      RA_ASSIGN_OR_RETURN(auto lo, ParseSignedNumber("as the lower bound of the range"));
      RA_TRY(Expect(Tok::kComma, "between the range bounds"));
      RA_ASSIGN_OR_RETURN(auto hi, ParseSignedNumber("as the upper bound of the range"));
      RA_TRY(Expect(Tok::kRBracket, "to close the range"));
      p.has_range = true;
      p.lo = lo;
      p.hi = hi;
    }
    RA_TRY(Expect(Tok::kSemicolon, "after the parameter declaration"));
    spec_.statements.push_back({Statement::Kind::kParam, static_cast<int>(spec_.params.size())});
    spec_.params.push_back(std::move(p));
    return {};
  }

  // signed_number := '-'? NUMBER
  Result<double> ParseSignedNumber(const std::string& context) {
    const bool negative = Peek().kind == Tok::kMinus;
    if (negative) Take();
    if (Peek().kind != Tok::kNumber) {
      return SpanError("unexpected_token",
                       "expected a number " + context + ", found " + DescribeToken(Peek()),
                       Peek().span);
    }
    const double v = Take().number;
    return negative ? -v : v;
  }

  // let := 'let' IDENT '=' expr ';'
  Status ParseLet() {
    Take();  // 'let'
    LetDecl l;
    RA_ASSIGN_OR_RETURN(auto name, Expect(Tok::kIdent, "after 'let'"));
    l.name = std::string(name.text);
    l.name_span = name.span;
    RA_TRY(Expect(Tok::kAssign, "after the name of let '" + l.name + "'"));
    RA_ASSIGN_OR_RETURN(auto root, ParseRootExpr());
    l.expr = root;
    RA_TRY(Expect(Tok::kSemicolon, "after the definition of '" + l.name + "'"));
    spec_.statements.push_back({Statement::Kind::kLet, static_cast<int>(spec_.lets.size())});
    spec_.lets.push_back(std::move(l));
    return {};
  }

  // root_expr := expr   (a let's or the final expression; the limits restart for each)
  Result<int> ParseRootExpr() {
    nodes_in_expr_ = 0;
    depth_ = 0;
    return ParseExpr();
  }

  // Nesting guard: parens, call arguments, ?: branches, unary operators and ^ exponents
  // each add one level.
  Status Enter(const Token& at) {
    if (++depth_ > kMaxNestingDepth) {
      return SpanError("nesting_too_deep",
                       "expected at most " + std::to_string(kMaxNestingDepth) +
                           " levels of nesting, found deeper nesting at " + DescribeToken(at),
                       at.span, ErrorKind::kLimit);
    }
    return {};
  }

  Result<int> AddNode(Node node) {
    if (++nodes_in_expr_ > kMaxNodesPerExpression) {
      return SpanError("expression_too_large",
                       "expected at most " + std::to_string(kMaxNodesPerExpression) +
                           " nodes in one expression, found more (split it with 'let')",
                       node.span, ErrorKind::kLimit);
    }
    spec_.nodes.push_back(std::move(node));
    return static_cast<int>(spec_.nodes.size()) - 1;
  }

  Span StartOf(int node) const { return spec_.nodes[static_cast<std::size_t>(node)].start; }

  Result<int> MakeBinary(const Token& op, int lhs, int rhs) {
    Node n;
    n.kind = NodeKind::kBinary;
    n.op = op.kind;
    n.span = op.span;
    n.start = StartOf(lhs);
    n.children = {lhs, rhs};
    return AddNode(std::move(n));
  }

  // expr := ternary
  Result<int> ParseExpr() {
    RA_TRY(Enter(Peek()));
    auto r = ParseTernary();
    --depth_;
    return r;
  }

  // ternary := or ('?' expr ':' expr)?
  Result<int> ParseTernary() {
    auto cond = ParseOr();
    if (!cond || Peek().kind != Tok::kQuestion) return cond;
    const Token& q = Take();
    auto then_e = ParseExpr();
    if (!then_e) return then_e;
    RA_TRY(Expect(Tok::kColon, "in the conditional 'c ? a : b'"));
    auto else_e = ParseExpr();
    if (!else_e) return else_e;
    Node n;
    n.kind = NodeKind::kTernary;
    n.span = q.span;
    n.start = StartOf(*cond);
    n.children = {*cond, *then_e, *else_e};
    return AddNode(std::move(n));
  }

  // Left-associative binary levels share one loop: level := next (OP next)*
  template <class Next>
  Result<int> ParseLeftAssoc(Next next, std::initializer_list<Tok> ops) {
    auto lhs = (this->*next)();
    if (!lhs) return lhs;
    for (;;) {
      const Tok k = Peek().kind;
      bool match = false;
      for (Tok o : ops) match = match || o == k;
      if (!match) return lhs;
      const Token& op = Take();
      auto rhs = (this->*next)();
      if (!rhs) return rhs;
      lhs = MakeBinary(op, *lhs, *rhs);
      if (!lhs) return lhs;
    }
  }

  // or := and ('||' and)*
  Result<int> ParseOr() { return ParseLeftAssoc(&Parser::ParseAnd, {Tok::kOrOr}); }
  // and := equality ('&&' equality)*
  Result<int> ParseAnd() { return ParseLeftAssoc(&Parser::ParseEquality, {Tok::kAndAnd}); }
  // equality := comparison (('==' | '!=') comparison)*
  Result<int> ParseEquality() {
    return ParseLeftAssoc(&Parser::ParseComparison, {Tok::kEq, Tok::kNe});
  }
  // comparison := additive (('<' | '<=' | '>' | '>=') additive)*
  Result<int> ParseComparison() {
    return ParseLeftAssoc(&Parser::ParseAdditive, {Tok::kLt, Tok::kLe, Tok::kGt, Tok::kGe});
  }
  // additive := multiplicative (('+' | '-') multiplicative)*
  Result<int> ParseAdditive() {
    return ParseLeftAssoc(&Parser::ParseMultiplicative, {Tok::kPlus, Tok::kMinus});
  }
  // multiplicative := unary (('*' | '/') unary)*
  Result<int> ParseMultiplicative() {
    return ParseLeftAssoc(&Parser::ParseUnary, {Tok::kStar, Tok::kSlash});
  }

  // unary := ('-' | '!') unary | power        (so -x^2 is -(x^2), as in mathematics)
  Result<int> ParseUnary() {
    if (Peek().kind != Tok::kMinus && Peek().kind != Tok::kBang) return ParsePower();
    const Token& op = Take();
    RA_TRY(Enter(op));
    auto operand = ParseUnary();
    --depth_;
    if (!operand) return operand;
    Node n;
    n.kind = NodeKind::kUnary;
    n.op = op.kind;
    n.span = op.span;
    n.start = op.span;
    n.children = {*operand};
    return AddNode(std::move(n));
  }

  // power := primary ('^' unary)?             (right-associative: 2^3^2 is 2^(3^2))
  Result<int> ParsePower() {
    auto base = ParsePrimary();
    if (!base || Peek().kind != Tok::kCaret) return base;
    const Token& op = Take();
    RA_TRY(Enter(op));
    auto exponent = ParseUnary();
    --depth_;
    if (!exponent) return exponent;
    return MakeBinary(op, *base, *exponent);
  }

  // primary := NUMBER | IDENT | IDENT '(' (expr (',' expr)*)? ')' | '(' expr ')'
  Result<int> ParsePrimary() {
    const Token& t = Peek();
    if (t.kind == Tok::kNumber) {
      Take();
      Node n;
      n.kind = NodeKind::kNumber;
      n.number = t.number;
      n.span = n.start = t.span;
      return AddNode(std::move(n));
    }
    if (t.kind == Tok::kIdent) return ParseNameOrCall();
    if (t.kind == Tok::kLParen) {
      Take();
      auto inner = ParseExpr();
      if (!inner) return inner;
      RA_TRY(Expect(Tok::kRParen, "to close '('"));
      spec_.nodes[static_cast<std::size_t>(*inner)].start = t.span;
      return inner;
    }
    return SpanError("unexpected_token", "expected an expression, found " + DescribeToken(t),
                     t.span);
  }

  // name_or_call := IDENT | IDENT '(' (expr (',' expr)*)? ')'
  Result<int> ParseNameOrCall() {
    const Token& name = Take();
    Node n;
    n.name = std::string(name.text);
    n.span = n.start = name.span;
    if (Peek().kind != Tok::kLParen) {
      n.kind = NodeKind::kName;
      return AddNode(std::move(n));
    }
    n.kind = NodeKind::kCall;
    Take();  // '('
    if (Peek().kind != Tok::kRParen) {
      for (;;) {
        auto arg = ParseExpr();
        if (!arg) return arg;
        n.children.push_back(*arg);
        if (Peek().kind != Tok::kComma) break;
        Take();
      }
    }
    RA_TRY(Expect(Tok::kRParen, "to close the arguments of '" + n.name + "('"));
    return AddNode(std::move(n));
  }

  const std::vector<Token>& toks_;
  std::size_t pos_ = 0;
  Spec spec_;
  int depth_ = 0;
  int nodes_in_expr_ = 0;
};

}  // namespace

Result<Spec> Parse(const std::vector<Token>& tokens) { return Parser(tokens).ParseSpec(); }

}  // namespace ra::reward
