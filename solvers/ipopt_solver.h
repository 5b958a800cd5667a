// Ipopt (interior point, MUMPS linear solver) behind our own types: solve a SparseNlp,
// get a SolveStatus, the final iterate with its multipliers, iterations and time. Ipopt
// is silenced (print_level 0, sb yes), never reads an options file, and is bounded by an
// iteration cap, a CPU-time cap (Ipopt's max_cpu_time) and a wall-clock cap (checked
// every iteration). Solves are serialised process-wide: the sequential MUMPS build that
// Debian's Ipopt 3.11 links is not thread-safe.
#pragma once

#include <atomic>
#include <string>
#include <vector>

#include "solvers/solve_status.h"
#include "solvers/sparse_nlp.h"

namespace ra::solvers {

struct IpoptOptions {
  int max_iterations = 500;           // Ipopt max_iter
  double max_cpu_s = 60.0;            // Ipopt max_cpu_time, s
  double max_wall_s = 60.0;           // wall-clock limit, s (intermediate callback)
  double tolerance = 1e-8;            // Ipopt tol (scaled NLP error)
  double acceptable_tolerance = 1e-6; // Ipopt acceptable_tol
  double constraint_tolerance = 1e-8; // Ipopt constr_viol_tol (absolute)
  bool exact_hessian = true;          // false: hessian_approximation limited-memory
  bool warm_start = false;            // start from `warm`'s multipliers too
  double mu_init = 0.1;               // initial barrier parameter (small for warm starts)
  const std::atomic<bool>* cancel = nullptr;  // stops the solve (status failed, "cancelled")
};

struct NlpSolution {
  SolveStatus status = SolveStatus::kFailed;
  std::string reason;            // Ipopt's return code name, or the exception's message
  int iterations = 0;            // interior-point iterations (restoration included)
  double solve_s = 0;            // wall time of the solve, s
  double objective = 0;          // f at `x`
  double max_violation = 0;      // max bound/constraint violation of `x`
  std::vector<double> x;         // final (best) iterate, n entries; empty if none
  std::vector<double> lambda;    // constraint multipliers, m entries
  std::vector<double> z_lo;      // lower-bound multipliers, n entries
  std::vector<double> z_hi;      // upper-bound multipliers, n entries
};

// Never throws; a library failure is status kFailed with the reason.
NlpSolution SolveWithIpopt(SparseNlp& nlp, const IpoptOptions& options,
                           const NlpSolution* warm = nullptr);

}  // namespace ra::solvers
