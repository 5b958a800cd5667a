// Lexer: UTF-8 source text -> tokens with line:col. Rejects, as error values, sources over
// kMaxSourceBytes, invalid UTF-8, non-ASCII bytes outside comments, unknown characters and
// malformed or unrepresentable numbers.
#pragma once

#include <string_view>
#include <vector>

#include "common/error.h"
#include "reward/token.h"

namespace ra::reward {

// The returned tokens end with one kEnd token and point into `source`.
Result<std::vector<Token>> Lex(std::string_view source);

}  // namespace ra::reward
