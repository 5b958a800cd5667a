#include "reward/lexer.h"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <string>

#include "reward/diagnostic.h"
#include "reward/limits.h"

namespace ra::reward {
namespace {

bool IsDigit(char c) { return c >= '0' && c <= '9'; }
bool IsIdentStart(char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_'; }
bool IsIdentChar(char c) { return IsIdentStart(c) || IsDigit(c); }

// Length of the UTF-8 sequence starting at s[i], or 0 if it is not well formed
// (overlong forms, surrogates and code points above U+10FFFF are rejected).
std::size_t Utf8SequenceLength(std::string_view s, std::size_t i) {
  const auto b0 = static_cast<unsigned char>(s[i]);
  if (b0 < 0x80) return 1;
  std::size_t len = 0;
  unsigned lo = 0x80, hi = 0xBF;  // allowed range of the second byte
  if (b0 >= 0xC2 && b0 <= 0xDF) {
    len = 2;
  } else if (b0 >= 0xE0 && b0 <= 0xEF) {
    len = 3;
    if (b0 == 0xE0) lo = 0xA0;
    if (b0 == 0xED) hi = 0x9F;
  } else if (b0 >= 0xF0 && b0 <= 0xF4) {
    len = 4;
    if (b0 == 0xF0) lo = 0x90;
    if (b0 == 0xF4) hi = 0x8F;
  } else {
    return 0;
  }
  if (i + len > s.size()) return 0;
  for (std::size_t k = 1; k < len; ++k) {
    const auto b = static_cast<unsigned char>(s[i + k]);
    const unsigned min = k == 1 ? lo : 0x80, max = k == 1 ? hi : 0xBF;
    if (b < min || b > max) return 0;
  }
  return len;
}

class Lexer {
 public:
  explicit Lexer(std::string_view src) : src_(src) {}

  Result<std::vector<Token>> Run() {
    std::vector<Token> out;
    for (;;) {
      RA_TRY(SkipSpaceAndComments());
      if (pos_ >= src_.size()) break;
      RA_ASSIGN_OR_RETURN(auto token, Next());
      out.push_back(token);
    }
    out.push_back(Token{Tok::kEnd, src_.substr(src_.size()), Here(), 0});
    return out;
  }

 private:
  Span Here() const { return Span{line_, static_cast<int>(pos_ - line_start_) + 1}; }

  void Advance(std::size_t n) {
    for (std::size_t k = 0; k < n; ++k, ++pos_) {
      if (src_[pos_] == '\n') {
        ++line_;
        line_start_ = pos_ + 1;
      }
    }
  }

  // Whitespace and `#` comments; comments may hold any valid UTF-8.
  Status SkipSpaceAndComments() {
    while (pos_ < src_.size()) {
      const char c = src_[pos_];
      if (c == ' ' || c == '\t' || c == '\r' || c == '\n') {
        Advance(1);
      } else if (c == '#') {
        while (pos_ < src_.size() && src_[pos_] != '\n') {
          const std::size_t len = Utf8SequenceLength(src_, pos_);
          if (len == 0) return BadByte("invalid UTF-8 byte", "invalid_utf8");
          pos_ += len;  // no newline inside a multi-byte sequence: line stays valid
        }
      } else {
        return {};
      }
    }
    return {};
  }

  std::unexpected<Error> BadByte(const char* what, const char* code) const {
    char buf[96];
    std::snprintf(buf, sizeof buf, "%s 0x%02X", what,
                  static_cast<unsigned>(static_cast<unsigned char>(src_[pos_])));
    return SpanError(code, buf, Here());
  }

  Result<Token> Next() {
    const char c = src_[pos_];
    if (IsDigit(c)) return LexNumber();
    if (IsIdentStart(c)) return LexIdent();
    if (static_cast<unsigned char>(c) >= 0x80) {
      if (Utf8SequenceLength(src_, pos_) == 0) return BadByte("invalid UTF-8 byte", "invalid_utf8");
      return SpanError("non_ascii",
                       "expected an ASCII character, found a non-ASCII character (byte " +
                           Quote(src_.substr(pos_, 1)) +
                           "); outside comments only ASCII is allowed",
                       Here());
    }
    return LexPunct();
  }

  Token Make(Tok kind, std::size_t len) {
    Token t{kind, src_.substr(pos_, len), Here(), 0};
    Advance(len);
    return t;
  }

  // number := ('0' | [1-9][0-9]*) ('.' [0-9]+)? ([eE] [+-]? [0-9]+)?   (JSON, unsigned)
  Result<Token> LexNumber() {
    std::size_t end = pos_;
    const auto digits = [&] {
      const std::size_t start = end;
      while (end < src_.size() && IsDigit(src_[end])) ++end;
      return end - start;
    };
    const std::size_t int_digits = digits();
    const auto bad = [&](const std::string& why) {
      std::size_t stop = end;
      while (stop < src_.size() && (IsIdentChar(src_[stop]) || src_[stop] == '.')) ++stop;
      return SpanError("invalid_number",
                       "expected a number, found " + Quote(src_.substr(pos_, stop - pos_)) +
                           " (" + why + ")",
                       Here());
    };
    if (int_digits > 1 && src_[pos_] == '0') return bad("leading zeros are not allowed");
    if (end < src_.size() && src_[end] == '.') {
      ++end;
      if (digits() == 0) return bad("a '.' must be followed by digits");
    }
    if (end < src_.size() && (src_[end] == 'e' || src_[end] == 'E')) {
      ++end;
      if (end < src_.size() && (src_[end] == '+' || src_[end] == '-')) ++end;
      if (digits() == 0) return bad("an exponent needs digits");
    }
    if (end < src_.size() && (IsIdentChar(src_[end]) || src_[end] == '.')) {
      return bad("a number must not run into letters or another '.'");
    }
    double value = 0;
    const auto res = std::from_chars(src_.data() + pos_, src_.data() + end, value);
    if (res.ec != std::errc() || !std::isfinite(value)) {
      return SpanError("number_out_of_range",
                       "expected a number representable as a double, found " +
                           Quote(src_.substr(pos_, end - pos_)),
                       Here());
    }
    Token t = Make(Tok::kNumber, end - pos_);
    t.number = value;
    return t;
  }

  Result<Token> LexIdent() {
    std::size_t end = pos_;
    while (end < src_.size() && IsIdentChar(src_[end])) ++end;
    const std::string_view word = src_.substr(pos_, end - pos_);
    Tok kind = Tok::kIdent;
    if (word == "param") kind = Tok::kParam;
    if (word == "let") kind = Tok::kLet;
    if (word == "in") kind = Tok::kIn;
    return Make(kind, word.size());
  }

  Result<Token> LexPunct() {
    const char c = src_[pos_];
    const char n = pos_ + 1 < src_.size() ? src_[pos_ + 1] : '\0';
    switch (c) {
      case '(': return Make(Tok::kLParen, 1);
      case ')': return Make(Tok::kRParen, 1);
      case '[': return Make(Tok::kLBracket, 1);
      case ']': return Make(Tok::kRBracket, 1);
      case ',': return Make(Tok::kComma, 1);
      case ';': return Make(Tok::kSemicolon, 1);
      case '?': return Make(Tok::kQuestion, 1);
      case ':': return Make(Tok::kColon, 1);
      case '+': return Make(Tok::kPlus, 1);
      case '-': return Make(Tok::kMinus, 1);
      case '*': return Make(Tok::kStar, 1);
      case '/': return Make(Tok::kSlash, 1);
      case '^': return Make(Tok::kCaret, 1);
      case '=': return n == '=' ? Make(Tok::kEq, 2) : Make(Tok::kAssign, 1);
      case '!': return n == '=' ? Make(Tok::kNe, 2) : Make(Tok::kBang, 1);
      case '<': return n == '=' ? Make(Tok::kLe, 2) : Make(Tok::kLt, 1);
      case '>': return n == '=' ? Make(Tok::kGe, 2) : Make(Tok::kGt, 1);
      case '|':
        if (n == '|') return Make(Tok::kOrOr, 2);
        return SpanError("unexpected_character", "expected '||', found a single '|'", Here());
      case '&':
        if (n == '&') return Make(Tok::kAndAnd, 2);
        return SpanError("unexpected_character", "expected '&&', found a single '&'", Here());
      default:
        break;
    }
    return SpanError("unexpected_character",
                     "expected a number, name, operator or '#' comment, found the character " +
                         Quote(src_.substr(pos_, 1)),
                     Here());
  }

  std::string_view src_;
  std::size_t pos_ = 0;
  std::size_t line_start_ = 0;
  int line_ = 1;
};

}  // namespace

Result<std::vector<Token>> Lex(std::string_view source) {
  if (source.size() > kMaxSourceBytes) {
    return SpanError("source_too_large",
                     "expected a spec of at most " + std::to_string(kMaxSourceBytes) +
                         " bytes, found " + std::to_string(source.size()) + " bytes",
                     Span{1, 1}, ErrorKind::kLimit);
  }
  return Lexer(source).Run();
}

std::string_view TokSpelling(Tok kind) {
  switch (kind) {
    case Tok::kEnd: return "end of input";
    case Tok::kNumber: return "a number";
    case Tok::kIdent: return "a name";
    case Tok::kParam: return "'param'";
    case Tok::kLet: return "'let'";
    case Tok::kIn: return "'in'";
    case Tok::kLParen: return "'('";
    case Tok::kRParen: return "')'";
    case Tok::kLBracket: return "'['";
    case Tok::kRBracket: return "']'";
    case Tok::kComma: return "','";
    case Tok::kSemicolon: return "';'";
    case Tok::kAssign: return "'='";
    case Tok::kQuestion: return "'?'";
    case Tok::kColon: return "':'";
    case Tok::kOrOr: return "'||'";
    case Tok::kAndAnd: return "'&&'";
    case Tok::kBang: return "'!'";
    case Tok::kEq: return "'=='";
    case Tok::kNe: return "'!='";
    case Tok::kLt: return "'<'";
    case Tok::kLe: return "'<='";
    case Tok::kGt: return "'>'";
    case Tok::kGe: return "'>='";
    case Tok::kPlus: return "'+'";
    case Tok::kMinus: return "'-'";
    case Tok::kStar: return "'*'";
    case Tok::kSlash: return "'/'";
    case Tok::kCaret: return "'^'";
  }
  return "?";
}

std::string DescribeToken(const Token& token) {
  switch (token.kind) {
    case Tok::kEnd: return "end of input";
    case Tok::kNumber: return "number " + Quote(token.text);
    case Tok::kIdent: return "name " + Quote(token.text);
    default: return std::string(TokSpelling(token.kind));
  }
}

}  // namespace ra::reward
