// Tokens of the reward DSL. A token refers into the source text; the source must outlive
// the token list (Compile keeps both inside one call).
#pragma once

#include <string_view>

#include "common/error.h"

namespace ra::reward {

enum class Tok {
  kEnd,       // end of input
  kNumber,    // JSON number without sign: 0, 12, 1.5, 2e-3
  kIdent,     // [A-Za-z_][A-Za-z0-9_]*
  kParam,     // keyword `param`
  kLet,       // keyword `let`
  kIn,        // keyword `in`
  kLParen, kRParen, kLBracket, kRBracket, kComma, kSemicolon, kAssign,  // ( ) [ ] , ; =
  kQuestion, kColon,                                                   // ? :
  kOrOr, kAndAnd, kBang,                                               // || && !
  kEq, kNe, kLt, kLe, kGt, kGe,                                        // == != < <= > >=
  kPlus, kMinus, kStar, kSlash, kCaret,                                // + - * / ^
};

struct Token {
  Tok kind = Tok::kEnd;
  std::string_view text;  // exact source bytes
  Span span;              // position of the first byte
  double number = 0;      // value when kind == kNumber
};

// "')'", "end of input", "identifier 'foo'": for "expected X, found Y" messages.
std::string DescribeToken(const Token& token);

// The spelling of a punctuation kind, e.g. "';'", for "expected ';'".
std::string_view TokSpelling(Tok kind);

}  // namespace ra::reward
