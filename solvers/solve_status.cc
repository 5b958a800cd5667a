#include "solvers/solve_status.h"

#include <array>

namespace ra::solvers {
namespace {

constexpr std::array<std::string_view, 6> kNames = {
    "optimal", "acceptable", "infeasible", "iteration_limit", "timeout", "failed"};

}  // namespace

std::string_view SolveStatusName(SolveStatus status) {
  return kNames[static_cast<std::size_t>(status)];
}

std::optional<SolveStatus> SolveStatusFromName(std::string_view name) {
  for (std::size_t i = 0; i < kNames.size(); ++i) {
    if (kNames[i] == name) return static_cast<SolveStatus>(i);
  }
  return std::nullopt;
}

int Severity(SolveStatus status) {
  switch (status) {
    case SolveStatus::kOptimal: return 0;
    case SolveStatus::kAcceptable: return 1;
    case SolveStatus::kIterationLimit: return 2;
    case SolveStatus::kTimeout: return 3;
    case SolveStatus::kInfeasible: return 4;
    case SolveStatus::kFailed: return 5;
  }
  return 5;
}

}  // namespace ra::solvers
