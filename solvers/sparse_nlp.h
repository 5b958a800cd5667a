// The seam between a nonlinear program and the NLP solver (Ipopt behind
// ipopt_solver.h): a problem with n variables and m constraints
//
//   min f(x)  s.t.  g_lo <= g(x) <= g_hi,  x_lo <= x <= x_hi,
//
// exact sparse Jacobian of g in triplet form and the lower triangle of the Hessian of
// the Lagrangian σ∇²f + Σ λ_i ∇²g_i. Structures are fixed for the life of the object
// and contain no duplicate entries. Evaluations return false on a numerical error
// (NaN, domain), which the solver treats as a failed trial step.
#pragma once

#include <vector>

namespace ra::solvers {

struct SparseEntry {
  int row;
  int col;
};

class SparseNlp {
 public:
  virtual ~SparseNlp() = default;

  virtual int NumVariables() const = 0;
  virtual int NumConstraints() const = 0;
  // Arrays of NumVariables() / NumConstraints() entries; ±1e19 means unbounded.
  virtual void Bounds(double* x_lo, double* x_hi, double* g_lo, double* g_hi) const = 0;
  virtual void StartingPoint(double* x) const = 0;
  virtual const std::vector<SparseEntry>& JacobianStructure() const = 0;
  virtual const std::vector<SparseEntry>& HessianStructure() const = 0;  // row >= col

  virtual bool Objective(const double* x, double* f) = 0;
  virtual bool Gradient(const double* x, double* grad) = 0;
  virtual bool Constraints(const double* x, double* g) = 0;
  virtual bool Jacobian(const double* x, double* values) = 0;
  virtual bool Hessian(const double* x, double obj_factor, const double* lambda,
                       double* values) = 0;
};

inline constexpr double kInfinity = 1e19;  // Ipopt's default "no bound"

}  // namespace ra::solvers
