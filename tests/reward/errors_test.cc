// Every compile error kind: stable code, exact line:col, and a message that names what
// was expected and what was found. Inputs are multi-line on purpose.
#include <string>

#include <gtest/gtest.h>

#include "reward/compiled_reward.h"
#include "reward/limits.h"

namespace ra::reward {
namespace {

struct Expected {
  std::string code;
  int line;
  int col;
  std::string message_part;
};

void ExpectError(std::string_view src, const Expected& want, const ParamOverrides& o = {}) {
  auto r = Compile(src, o);
  ASSERT_FALSE(r.has_value()) << "compiled unexpectedly:\n" << src;
  const Error& e = r.error();
  EXPECT_EQ(e.code, want.code) << e.message;
  EXPECT_EQ(e.span.line, want.line) << e.code << ": " << e.message;
  EXPECT_EQ(e.span.col, want.col) << e.code << ": " << e.message;
  EXPECT_NE(e.message.find(want.message_part), std::string::npos)
      << "message '" << e.message << "' lacks '" << want.message_part << "'";
}

TEST(Errors, UnknownVariableSuggestsClosestName) {
  ExpectError("# heading\nlet a = 1;\n  cos(phi) - a",
              {"unknown_identifier", 3, 7, "unknown variable 'phi' — did you mean 'psi'?"});
}

TEST(Errors, UnknownVariableSuggestsDeclaredNames) {
  ExpectError("param lambda = 1;\nlet along = vx;\nalong - lamda",
              {"unknown_identifier", 3, 9, "did you mean 'lambda'?"});
  ExpectError("let x = 1;\nx + zzzzzz", {"unknown_identifier", 2, 5, "unknown variable 'zzzzzz'"});
}

TEST(Errors, UnknownFunctionSuggestsBuiltin) {
  ExpectError("let a = d;\n\na + coss(psi)",
              {"unknown_identifier", 3, 5, "unknown function 'coss' — did you mean 'cos'?"});
}

TEST(Errors, PositionsCountBytesAndSurviveWindowsLineEnds) {
  ExpectError("let a = 1;\r\n\ta + phi", {"unknown_identifier", 2, 6, "did you mean 'psi'?"});
}

TEST(Errors, WrongArity) {
  ExpectError("let a = 1;\nclamp(d,\n  0)", {"wrong_arity", 2, 1, "expected 3 arguments"});
  ExpectError("\n  atan2(d)", {"wrong_arity", 2, 3, "found 1"});
  ExpectError("abs()", {"wrong_arity", 1, 1, "expected 1 argument for abs(x), found 0"});
}

TEST(Errors, TypeMismatch) {
  ExpectError("let a = 1;\na + off_track", {"type_mismatch", 2, 5, "expected a number"});
  ExpectError("let a = 1;\n  a ? 1 : 2", {"type_mismatch", 2, 3, "expected a bool as the condition"});
  ExpectError("off_track ?\n off_track : 1", {"type_mismatch", 2, 2, "found bool"});
  ExpectError("let c = d < 1;\nc", {"type_mismatch", 2, 1, "final expression to be a number"});
  ExpectError("1 +\n (d == off_track)", {"type_mismatch", 2, 5, "found number and bool"});
  ExpectError("\n!d ? 1 : 0", {"type_mismatch", 2, 2, "expected a bool after unary '!'"});
  ExpectError("d && 1 ? 1 : 0", {"type_mismatch", 1, 1, "expected a bool left of '&&'"});
  ExpectError("cos(\n off_track)", {"type_mismatch", 2, 2, "argument 1 of cos()"});
}

TEST(Errors, DuplicateName) {
  ExpectError("param k = 1;\nlet k = 2;\nk", {"duplicate_name", 2, 5, "already declared at 1:7"});
  ExpectError("\nlet psi = 2;\npsi", {"duplicate_name", 2, 5, "step variable"});
  ExpectError("param cos = 2;\n1", {"duplicate_name", 1, 7, "built-in function"});
}

TEST(Errors, UseBeforeDefinition) {
  ExpectError("let a = b + 1;\nlet b = 2;\na",
              {"use_before_definition", 1, 9, "definition later, at 2:5"});
  ExpectError("let a =\n  a + 1;\na", {"use_before_definition", 2, 3, "'a'"});
  ExpectError("let x = k;\nparam k = 1;\nx", {"use_before_definition", 1, 9, "'k'"});
}

TEST(Errors, ParameterOutsideItsRange) {
  ExpectError("param ok = 1 in [0, 2];\nparam eta = 2 in [0.01, 1];\neta",
              {"param_out_of_range", 2, 13, "inside its range [0.01, 1], found 2"});
  ExpectError("param p = -3 in [-2, 0];\np", {"param_out_of_range", 1, 11, "found -3"});
  ExpectError("param p = 1 in [5, 0];\np", {"invalid_range", 1, 16, "lo <= hi"});
}

TEST(Errors, OverrideOutsideRangeOrUnknown) {
  const std::string src = "param lambda = 1 in [0, 5];\nlambda * d";
  ExpectError(src, {"param_out_of_range", 1, 7, "found 7"}, {{"lambda", 7.0}});
  auto r = Compile(src, {{"lamda", 1.0}});
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, "unknown_param");
  EXPECT_EQ(r.error().field, "lamda");
  EXPECT_NE(r.error().message.find("did you mean 'lambda'?"), std::string::npos);
  EXPECT_TRUE(Compile(src, {{"lambda", 5.0}}).has_value());
}

TEST(Errors, EmptySpec) {
  ExpectError("", {"empty_spec", 1, 1, "expected a reward expression"});
  ExpectError("# only a comment\n   \n", {"empty_spec", 3, 1, "empty spec"});
  ExpectError("param p = 1;\nlet a = p;\n", {"missing_expression", 3, 1, "found end of input"});
}

TEST(Errors, TrailingInput) {
  ExpectError("d\n  psi", {"trailing_input", 2, 3, "found name 'psi'"});
  ExpectError("d;\nlet a = 1;", {"trailing_input", 2, 1, "statements must come before"});
  ExpectError("(d))", {"trailing_input", 1, 4, "found ')'"});
}

TEST(Errors, SyntaxErrorsNameExpectedAndFound) {
  ExpectError("let a = ;\na", {"unexpected_token", 1, 9, "expected an expression, found ';'"});
  ExpectError("let a = d\na", {"unexpected_token", 2, 1, "expected ';' after the definition of 'a'"});
  ExpectError("param p = d;\np", {"unexpected_token", 1, 11, "expected a number"});
  ExpectError("(d + 1", {"unexpected_token", 1, 7, "expected ')' to close '(', found end of input"});
  ExpectError("d ? 1\n 2", {"unexpected_token", 2, 2, "expected ':'"});
  ExpectError("d = 1", {"trailing_input", 1, 3, "found '='"});
  ExpectError("1 + 2 &\n 3", {"unexpected_character", 1, 7, "expected '&&'"});
  ExpectError("1 + $", {"unexpected_character", 1, 5, "'$'"});
}

TEST(Errors, BadNumbers) {
  ExpectError("1 +\n 007", {"invalid_number", 2, 2, "leading zeros"});
  ExpectError("1.", {"invalid_number", 1, 1, "digits"});
  ExpectError("2e", {"invalid_number", 1, 1, "exponent"});
  ExpectError("1e999", {"number_out_of_range", 1, 1, "'1e999'"});
  ExpectError("\n  12abc", {"invalid_number", 2, 3, "'12abc'"});
}

TEST(Errors, NonAsciiOutsideComments) {
  // A comment may hold any UTF-8; code may not.
  EXPECT_TRUE(Compile("# Schräglage ψ in Grad\npsi").has_value());
  ExpectError("# ok\nlet a = 1;\na + ψ", {"non_ascii", 3, 5, "non-ASCII"});
  ExpectError("# bad \xFF byte\n1", {"invalid_utf8", 1, 7, "invalid UTF-8"});
}

TEST(Errors, FunctionsAndValuesAreNotInterchangeable) {
  ExpectError("1 +\n  cos", {"not_a_value", 2, 3, "call it as cos(x)"});
  ExpectError("d(1)", {"not_a_function", 1, 1, "expected a function"});
}

TEST(Errors, SourceOver16KiB) {
  std::string src = "1";
  src += std::string(kMaxSourceBytes, ' ');
  auto r = Compile(src);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, "source_too_large");
  EXPECT_EQ(r.error().kind, ErrorKind::kLimit);
  EXPECT_NE(r.error().message.find("16384"), std::string::npos);
  // Exactly at the limit is fine.
  EXPECT_TRUE(Compile("1" + std::string(kMaxSourceBytes - 1, ' ')).has_value());
}

TEST(Errors, NestingDeeperThan64) {
  // The top-level expression is level 1, so 63 parentheses are the most allowed.
  const auto nested = [](int n) {
    return "let a = 1;\n" + std::string(static_cast<std::size_t>(n), '(') + "d" +
           std::string(static_cast<std::size_t>(n), ')');
  };
  EXPECT_TRUE(Compile(nested(63)).has_value());
  auto r = Compile(nested(64));
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, "nesting_too_deep");
  EXPECT_EQ(r.error().span.line, 2);
  EXPECT_EQ(r.error().span.col, 65);  // "d", the first token at level 65
  ExpectError("\n" + std::string(70, '-') + "d", {"nesting_too_deep", 2, 64, "at most 64"});
}

TEST(Errors, MoreThan256NodesPerExpression) {
  // "d+d+...": n terms make 2n-1 nodes. 128 terms = 255 nodes, fine; 129 = 257.
  const auto sum = [](int terms) {
    std::string s = "let x = 1;\nlet big = d";
    for (int i = 1; i < terms; ++i) s += "+d";
    return s + ";\nbig";
  };
  EXPECT_TRUE(Compile(sum(128)).has_value());
  auto r = Compile(sum(129));
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, "expression_too_large");
  EXPECT_EQ(r.error().span.line, 2);
  EXPECT_NE(r.error().message.find("256"), std::string::npos);
  // The limit is per expression: two lets of 255 nodes each are fine.
  std::string two = "let a = d";
  for (int i = 1; i < 128; ++i) two += "+d";
  two += ";\nlet b = a";
  for (int i = 1; i < 128; ++i) two += "+a";
  EXPECT_TRUE(Compile(two + ";\nb").has_value());
}

TEST(Errors, ErrorsAreValuesWithKinds) {
  auto r = Compile("cos(phi)");
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().kind, ErrorKind::kParse);
  EXPECT_EQ(Describe(r.error()).rfind("1:5: ", 0), 0u);
}

}  // namespace
}  // namespace ra::reward
