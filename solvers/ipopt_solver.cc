#include "solvers/ipopt_solver.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <mutex>
#include <sstream>

#include <coin/IpIpoptApplication.hpp>
#include <coin/IpTNLP.hpp>

namespace ra::solvers {
namespace {

using Ipopt::Index;
using Ipopt::Number;
using Clock = std::chrono::steady_clock;

std::mutex& IpoptMutex() {
  static std::mutex m;
  return m;
}

std::string_view SolverReturnName(Ipopt::SolverReturn s) {
  switch (s) {
    case Ipopt::SUCCESS: return "success";
    case Ipopt::MAXITER_EXCEEDED: return "maximum iterations exceeded";
    case Ipopt::CPUTIME_EXCEEDED: return "maximum CPU time exceeded";
    case Ipopt::STOP_AT_TINY_STEP: return "search direction became too small";
    case Ipopt::STOP_AT_ACCEPTABLE_POINT: return "solved to acceptable level";
    case Ipopt::LOCAL_INFEASIBILITY: return "converged to a point of local infeasibility";
    case Ipopt::USER_REQUESTED_STOP: return "stopped by the caller";
    case Ipopt::FEASIBLE_POINT_FOUND: return "feasible point found";
    case Ipopt::DIVERGING_ITERATES: return "iterates diverging";
    case Ipopt::RESTORATION_FAILURE: return "restoration phase failed";
    case Ipopt::ERROR_IN_STEP_COMPUTATION: return "error in step computation";
    case Ipopt::INVALID_NUMBER_DETECTED: return "invalid number (NaN/Inf) in a function";
    case Ipopt::TOO_FEW_DEGREES_OF_FREEDOM: return "too few degrees of freedom";
    case Ipopt::INVALID_OPTION: return "invalid option";
    case Ipopt::OUT_OF_MEMORY: return "out of memory";
    case Ipopt::INTERNAL_ERROR: return "internal error";
    default: return "unknown Ipopt status";
  }
}

// The TNLP adapter: forwards to the SparseNlp and records the final iterate.
class Adapter : public Ipopt::TNLP {
 public:
  Adapter(SparseNlp& nlp, const IpoptOptions& options, const NlpSolution* warm,
          Clock::time_point deadline)
      : nlp_(nlp), options_(options), warm_(warm), deadline_(deadline) {}

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac, Index& nnz_h,
                    IndexStyleEnum& style) override {
    n = nlp_.NumVariables();
    m = nlp_.NumConstraints();
    nnz_jac = static_cast<Index>(nlp_.JacobianStructure().size());
    nnz_h = static_cast<Index>(nlp_.HessianStructure().size());
    style = C_STYLE;
    return true;
  }

  bool get_bounds_info(Index, Number* x_l, Number* x_u, Index, Number* g_l,
                       Number* g_u) override {
    nlp_.Bounds(x_l, x_u, g_l, g_u);
    return true;
  }

  bool get_starting_point(Index n, bool init_x, Number* x, bool init_z, Number* z_l,
                          Number* z_u, Index m, bool init_lambda, Number* lambda) override {
    if (init_x) nlp_.StartingPoint(x);
    const bool have = warm_ != nullptr && static_cast<Index>(warm_->lambda.size()) == m &&
                      static_cast<Index>(warm_->z_lo.size()) == n;
    if (init_z) {
      if (!have) return false;
      std::copy(warm_->z_lo.begin(), warm_->z_lo.end(), z_l);
      std::copy(warm_->z_hi.begin(), warm_->z_hi.end(), z_u);
    }
    if (init_lambda) {
      if (!have) return false;
      std::copy(warm_->lambda.begin(), warm_->lambda.end(), lambda);
    }
    return true;
  }

  bool eval_f(Index, const Number* x, bool, Number& f) override { return nlp_.Objective(x, &f); }
  bool eval_grad_f(Index, const Number* x, bool, Number* g) override {
    return nlp_.Gradient(x, g);
  }
  bool eval_g(Index, const Number* x, bool, Index, Number* g) override {
    return nlp_.Constraints(x, g);
  }

  bool eval_jac_g(Index, const Number* x, bool, Index, Index nele, Index* rows, Index* cols,
                  Number* values) override {
    if (values == nullptr) {
      const auto& s = nlp_.JacobianStructure();
      for (Index k = 0; k < nele; ++k) {
        rows[k] = s[static_cast<std::size_t>(k)].row;
        cols[k] = s[static_cast<std::size_t>(k)].col;
      }
      return true;
    }
    return nlp_.Jacobian(x, values);
  }

  bool eval_h(Index, const Number* x, bool, Number obj_factor, Index, const Number* lambda,
              bool, Index nele, Index* rows, Index* cols, Number* values) override {
    if (values == nullptr) {
      const auto& s = nlp_.HessianStructure();
      for (Index k = 0; k < nele; ++k) {
        rows[k] = s[static_cast<std::size_t>(k)].row;
        cols[k] = s[static_cast<std::size_t>(k)].col;
      }
      return true;
    }
    return nlp_.Hessian(x, obj_factor, lambda, values);
  }

  bool intermediate_callback(Ipopt::AlgorithmMode, Index iter, Number, Number, Number, Number,
                             Number, Number, Number, Number, Index, const Ipopt::IpoptData*,
                             Ipopt::IpoptCalculatedQuantities*) override {
    iterations_ = iter;
    if (options_.cancel != nullptr && options_.cancel->load(std::memory_order_relaxed)) {
      cancelled_ = true;
      return false;
    }
    if (Clock::now() > deadline_) {
      wall_timeout_ = true;
      return false;
    }
    return true;
  }

  void finalize_solution(Ipopt::SolverReturn status, Index n, const Number* x,
                         const Number* z_l, const Number* z_u, Index m, const Number* g,
                         const Number* lambda, Number obj_value, const Ipopt::IpoptData*,
                         Ipopt::IpoptCalculatedQuantities*) override {
    finalized_ = true;
    status_ = status;
    result_.objective = obj_value;
    if (x == nullptr) return;
    result_.x.assign(x, x + n);
    if (z_l != nullptr) result_.z_lo.assign(z_l, z_l + n);
    if (z_u != nullptr) result_.z_hi.assign(z_u, z_u + n);
    if (lambda != nullptr) result_.lambda.assign(lambda, lambda + m);
    std::vector<double> xl(static_cast<std::size_t>(n)), xu(xl.size());
    std::vector<double> gl(static_cast<std::size_t>(m)), gu(gl.size());
    nlp_.Bounds(xl.data(), xu.data(), gl.data(), gu.data());
    double viol = 0;
    for (Index i = 0; i < n; ++i) {
      viol = std::max({viol, xl[static_cast<std::size_t>(i)] - x[i], x[i] - xu[static_cast<std::size_t>(i)]});
    }
    if (g != nullptr) {
      for (Index j = 0; j < m; ++j) {
        viol = std::max({viol, gl[static_cast<std::size_t>(j)] - g[j], g[j] - gu[static_cast<std::size_t>(j)]});
      }
    }
    result_.max_violation = viol;
  }

  NlpSolution TakeResult() { return std::move(result_); }
  bool finalized() const { return finalized_; }
  Ipopt::SolverReturn status() const { return status_; }
  int iterations() const { return iterations_; }
  bool cancelled() const { return cancelled_; }
  bool wall_timeout() const { return wall_timeout_; }

 private:
  SparseNlp& nlp_;
  const IpoptOptions& options_;
  const NlpSolution* warm_;
  Clock::time_point deadline_;
  NlpSolution result_;
  Ipopt::SolverReturn status_ = Ipopt::INTERNAL_ERROR;
  bool finalized_ = false;
  bool cancelled_ = false;
  bool wall_timeout_ = false;
  int iterations_ = 0;
};

SolveStatus MapStatus(const Adapter& a) {
  if (a.cancelled()) return SolveStatus::kFailed;
  if (a.wall_timeout()) return SolveStatus::kTimeout;
  switch (a.status()) {
    case Ipopt::SUCCESS: return SolveStatus::kOptimal;
    case Ipopt::STOP_AT_ACCEPTABLE_POINT: return SolveStatus::kAcceptable;
    case Ipopt::LOCAL_INFEASIBILITY: return SolveStatus::kInfeasible;
    case Ipopt::MAXITER_EXCEEDED: return SolveStatus::kIterationLimit;
    case Ipopt::CPUTIME_EXCEEDED: return SolveStatus::kTimeout;
    default: return SolveStatus::kFailed;
  }
}

void SetOptions(Ipopt::OptionsList& o, const IpoptOptions& opt, bool warm) {
  o.SetIntegerValue("print_level", 0);
  o.SetStringValue("sb", "yes");
  o.SetStringValue("option_file_name", "");
  o.SetIntegerValue("max_iter", opt.max_iterations);
  o.SetNumericValue("max_cpu_time", opt.max_cpu_s);
  o.SetNumericValue("tol", opt.tolerance);
  o.SetNumericValue("acceptable_tol", opt.acceptable_tolerance);
  o.SetNumericValue("constr_viol_tol", opt.constraint_tolerance);
  o.SetStringValue("hessian_approximation", opt.exact_hessian ? "exact" : "limited-memory");
  o.SetStringValue("linear_solver", "mumps");
  o.SetNumericValue("mu_init", opt.mu_init);
  if (warm) {
    o.SetStringValue("warm_start_init_point", "yes");
    o.SetNumericValue("warm_start_bound_push", 1e-9);
    o.SetNumericValue("warm_start_mult_bound_push", 1e-9);
  }
}

}  // namespace

NlpSolution SolveWithIpopt(SparseNlp& nlp, const IpoptOptions& options,
                           const NlpSolution* warm) {
  const Clock::time_point start = Clock::now();
  const bool use_warm = options.warm_start && warm != nullptr && !warm->lambda.empty();
  NlpSolution out;
  try {
    std::lock_guard<std::mutex> lock(IpoptMutex());
    const auto wall = std::chrono::duration<double>(std::max(options.max_wall_s, 0.0));
    const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(wall);
    Ipopt::SmartPtr<Adapter> adapter =
        new Adapter(nlp, options, use_warm ? warm : nullptr, deadline);
    Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
    SetOptions(*app->Options(), options, use_warm);
    std::istringstream no_options_file;  // never read ipopt.opt from the working directory
    if (app->Initialize(no_options_file) != Ipopt::Solve_Succeeded) {
      out.reason = "Ipopt failed to initialise";
    } else {
      const Ipopt::ApplicationReturnStatus rc = app->OptimizeTNLP(Ipopt::GetRawPtr(adapter));
      if (adapter->finalized()) {
        out = adapter->TakeResult();
        out.status = MapStatus(*adapter);
        out.reason = adapter->cancelled()      ? "cancelled"
                     : adapter->wall_timeout() ? "wall-clock limit reached"
                                               : std::string(SolverReturnName(adapter->status()));
      } else {
        out.reason = "Ipopt returned code " + std::to_string(static_cast<int>(rc)) +
                     " before producing an iterate";
      }
      out.iterations = adapter->iterations();
    }
  } catch (const std::exception& e) {
    out = NlpSolution{};
    out.reason = std::string("Ipopt threw: ") + e.what();
  } catch (...) {
    out = NlpSolution{};
    out.reason = "Ipopt threw an unknown exception";
  }
  out.solve_s = std::chrono::duration<double>(Clock::now() - start).count();
  return out;
}

}  // namespace ra::solvers
