// Syntax tree of a reward spec. Nodes live in one arena (Spec::nodes) and refer to each
// other by index, so copying a Spec copies the tree with no pointers to fix up (nodes
// still own their names and child lists: a copy is deep, not a memcpy).
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "common/error.h"
#include "reward/token.h"

namespace ra::reward {

enum class NodeKind {
  kNumber,   // literal
  kName,     // variable, parameter or let
  kUnary,    // op child[0]; op is kMinus or kBang
  kBinary,   // child[0] op child[1]
  kTernary,  // child[0] ? child[1] : child[2]
  kCall,     // name(args...)
};

struct Node {
  NodeKind kind = NodeKind::kNumber;
  Tok op = Tok::kEnd;         // operator token for kUnary / kBinary
  double number = 0;          // value for kNumber
  std::string name;           // identifier for kName / kCall
  Span span;                  // operator, name or literal position (errors point here)
  Span start;                 // first token of the whole subexpression
  std::vector<int> children;  // operand / argument node indices
};

struct ParamDecl {
  std::string name;
  Span name_span;
  double value = 0;
  Span value_span;
  bool has_range = false;
  double lo = 0, hi = 0;  // declared range when has_range
  Span range_span;        // the '[' of the range
};

struct LetDecl {
  std::string name;
  Span name_span;
  int expr = -1;  // root node
};

// One statement in source order (params and lets interleave; order matters for
// use-before-definition).
struct Statement {
  enum class Kind { kParam, kLet } kind;
  int index;  // into Spec::params or Spec::lets
};

struct Spec {
  std::vector<Node> nodes;
  std::vector<ParamDecl> params;
  std::vector<LetDecl> lets;
  std::vector<Statement> statements;
  int final_expr = -1;  // root of the reward expression
};

}  // namespace ra::reward
