// A solver's outcome is data (OMPL's PlannerStatus): a status, the best iterate and the
// effort spent. Nothing a library throws leaves solvers/: the adapters catch and report
// kFailed with the reason.
#pragma once

#include <optional>
#include <string>
#include <string_view>

namespace ra::solvers {

enum class SolveStatus {
  kOptimal,         // converged to the requested tolerance
  kAcceptable,      // converged to the looser "acceptable" tolerance
  kInfeasible,      // the solver proved (locally) that no feasible point exists
  kIterationLimit,  // stopped at the iteration cap
  kTimeout,         // stopped at the time limit
  kFailed,          // anything else (restoration failure, NaN, library error): see reason
};

std::string_view SolveStatusName(SolveStatus status);
std::optional<SolveStatus> SolveStatusFromName(std::string_view name);

// True for the statuses whose iterate satisfies the constraints to tolerance.
inline bool Converged(SolveStatus s) {
  return s == SolveStatus::kOptimal || s == SolveStatus::kAcceptable;
}

// Orders statuses from best to worst (a receding-horizon run reports its worst step).
int Severity(SolveStatus status);

}  // namespace ra::solvers
