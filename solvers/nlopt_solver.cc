#include "solvers/nlopt_solver.h"

#include <algorithm>
#include <chrono>
#include <exception>

#include <nlopt.hpp>

namespace ra::solvers {
namespace {

struct Context {
  const BoxObjective* f;
  BoxResult* result;
  bool stopped = false;
  std::string stop_reason;
};

double Trampoline(const std::vector<double>& x, std::vector<double>& grad, void* data) {
  auto* ctx = static_cast<Context*>(data);
  if (!grad.empty()) std::fill(grad.begin(), grad.end(), 0.0);  // derivative-free
  std::optional<double> v;
  try {
    v = (*ctx->f)(x);
  } catch (const std::exception& e) {
    ctx->stop_reason = std::string("objective threw: ") + e.what();
  } catch (...) {
    ctx->stop_reason = "objective threw an unknown exception";
  }
  if (!v) {
    ctx->stopped = true;
    if (ctx->stop_reason.empty()) ctx->stop_reason = "objective requested a stop";
    throw nlopt::forced_stop();
  }
  BoxResult& r = *ctx->result;
  r.trace.push_back({x, *v});
  if (r.trace.size() == 1 || *v > r.best_value) {
    r.best_value = *v;
    r.best_x = x;
  }
  return *v;
}

std::string_view ResultName(nlopt::result r) {
  switch (r) {
    case nlopt::SUCCESS: return "success";
    case nlopt::STOPVAL_REACHED: return "stopval reached";
    case nlopt::FTOL_REACHED: return "ftol reached";
    case nlopt::XTOL_REACHED: return "xtol reached";
    case nlopt::MAXEVAL_REACHED: return "evaluation budget reached";
    case nlopt::MAXTIME_REACHED: return "time limit reached";
    default: return "nlopt failure";
  }
}

}  // namespace

std::optional<BoxAlgorithm> BoxAlgorithmFromName(std::string_view name) {
  if (name == "bobyqa") return BoxAlgorithm::kBobyqa;
  if (name == "direct" || name == "direct-l") return BoxAlgorithm::kDirectL;
  return std::nullopt;
}

std::string_view BoxAlgorithmName(BoxAlgorithm a) {
  return a == BoxAlgorithm::kBobyqa ? "bobyqa" : "direct";
}

BoxResult MaximizeInBox(const BoxObjective& f, const std::vector<double>& lo,
                        const std::vector<double>& hi, const std::vector<double>& x0,
                        const BoxOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  BoxResult result;
  Context ctx{&f, &result, false, {}};
  const unsigned n = static_cast<unsigned>(lo.size());
  try {
    if (n == 0 || hi.size() != n || x0.size() != n) {
      result.reason = "box and start point must have the same non-zero dimension";
    } else {
      nlopt::opt opt(options.algorithm == BoxAlgorithm::kBobyqa ? nlopt::LN_BOBYQA
                                                                : nlopt::GN_DIRECT_L,
                     n);
      opt.set_lower_bounds(lo);
      opt.set_upper_bounds(hi);
      opt.set_max_objective(Trampoline, &ctx);
      opt.set_maxeval(std::max(options.max_evaluations, 1));
      opt.set_xtol_rel(options.x_tolerance);
      if (options.max_s > 0) opt.set_maxtime(options.max_s);
      if (options.algorithm == BoxAlgorithm::kBobyqa) {
        std::vector<double> step(n);
        for (unsigned i = 0; i < n; ++i) {
          step[i] = options.initial_step > 0 ? options.initial_step : 0.25 * (hi[i] - lo[i]);
        }
        opt.set_initial_step(step);
      }
      std::vector<double> x = x0;
      for (unsigned i = 0; i < n; ++i) x[i] = std::clamp(x[i], lo[i], hi[i]);
      double value = 0;
      const nlopt::result r = opt.optimize(x, value);
      result.reason = std::string(ResultName(r));
      result.status = r == nlopt::MAXEVAL_REACHED   ? SolveStatus::kIterationLimit
                      : r == nlopt::MAXTIME_REACHED ? SolveStatus::kTimeout
                                                    : SolveStatus::kOptimal;
    }
  } catch (const nlopt::forced_stop&) {
    result.status = SolveStatus::kFailed;
    result.reason = ctx.stop_reason;
  } catch (const std::exception& e) {
    // NLopt reports roundoff-limited convergence as an exception; keep the best point.
    result.status = result.trace.empty() ? SolveStatus::kFailed : SolveStatus::kAcceptable;
    result.reason = std::string("nlopt: ") + e.what();
  } catch (...) {
    result.status = SolveStatus::kFailed;
    result.reason = "nlopt threw an unknown exception";
  }
  result.solve_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace ra::solvers
