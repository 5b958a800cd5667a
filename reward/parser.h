// Recursive-descent parser: tokens -> Spec. Enforces the nesting-depth and
// nodes-per-expression limits while building, so later passes can recurse safely.
#pragma once

#include <vector>

#include "common/error.h"
#include "reward/ast.h"
#include "reward/token.h"

namespace ra::reward {

Result<Spec> Parse(const std::vector<Token>& tokens);

}  // namespace ra::reward
