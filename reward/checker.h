// Checker: resolves every name (step variable, parameter, let, function), checks types
// (number vs bool), arities, duplicate names, use before definition, parameter ranges and
// overrides. Its output is what code generation (codegen.h) and the audit lower from.
#pragma once

#include <cstdint>
#include <vector>

#include "common/error.h"
#include "reward/ast.h"
#include "reward/params.h"

namespace ra::reward {

enum class Type : std::uint8_t { kNumber, kBool };

struct Binding {
  enum class Kind : std::uint8_t { kNone, kVar, kParam, kLet, kFunction };
  Kind kind = Kind::kNone;
  int index = -1;  // Var index, param index, let index or builtin index
};

struct CheckedSpec {
  Spec spec;
  std::vector<Type> node_types;   // per node
  std::vector<Binding> bindings;  // per node; kNone for operators and literals
  std::vector<Type> let_types;    // per let
  std::vector<ParamInfo> params;  // per param, overrides applied
};

Result<CheckedSpec> Check(Spec spec, const ParamOverrides& overrides);

}  // namespace ra::reward
