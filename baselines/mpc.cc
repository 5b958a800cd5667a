#include "baselines/mpc.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include <fmt/format.h>

#include "baselines/continuous_drive.h"
#include "baselines/reference_policies.h"
#include "solvers/ipopt_solver.h"
#include "sim/pure_pursuit.h"
#include "solvers/lane_ocp.h"

namespace ra::baselines {
namespace {

using solvers::LaneOcp;
using solvers::NlpSolution;
using solvers::SolveStatus;
using Clock = std::chrono::steady_clock;

// Accumulates every candidate's return along a drive, stopping after the step that
// leaves the lane (as sim::RunEpisode does).
class ReturnMeter {
 public:
  explicit ReturnMeter(const std::vector<ScoredReward>& c) : candidates_(c), sums_(c.size(), 0) {}
  void Add(const ContinuousDrive& drive) {
    if (candidates_.empty()) return;
    const reward::StepVars v = drive.Vars();
    for (std::size_t i = 0; i < candidates_.size(); ++i) {
      if (candidates_[i].reward) sums_[i] += candidates_[i].reward->Evaluate(v);
    }
  }
  std::vector<std::pair<std::string, double>> Take() const {
    std::vector<std::pair<std::string, double>> out;
    for (std::size_t i = 0; i < candidates_.size(); ++i) out.emplace_back(candidates_[i].name, sums_[i]);
    return out;
  }

 private:
  const std::vector<ScoredReward>& candidates_;
  std::vector<double> sums_;
};

MpcStep Row(const ContinuousDrive& drive, double ddelta) {
  const sim::EnvState& s = drive.state();
  return {s.t, s.x, s.y, s.s, s.d, s.psi, s.delta, ddelta};
}

solvers::OcpState StateOf(const sim::EnvState& s) { return {s.x, s.y, s.theta, s.delta}; }

// Pure pursuit's continuous steering increment in the drive's current state.
double PursuitIncrement(const ContinuousDrive& drive, const PurePursuitPolicy& pp) {
  const sim::EnvConfig& c = drive.env().config();
  const double wanted = std::clamp(pp.WantedSteering(drive.env()), -c.delta_max, c.delta_max);
  return std::clamp(wanted - drive.state().delta, -c.steer_step, c.steer_step);
}

// Rolls `steps` steps out from `from`: the first controls from `controls`, then pure
// pursuit. Returns the stage-wise NLP vector (shorter if the episode ends first).
std::vector<double> RollOutGuess(const sim::LaneEnv& from, int steps,
                                 const std::vector<double>& controls) {
  ContinuousDrive drive(from);
  const PurePursuitPolicy pp;
  std::vector<double> w;
  w.reserve(static_cast<std::size_t>(LaneOcp::kStride * steps + 4));
  auto push_state = [&w](const sim::EnvState& s) {
    for (double v : {s.x, s.y, s.theta, s.delta}) w.push_back(v);
  };
  push_state(drive.state());
  for (int k = 0; k < steps && !drive.truncated(); ++k) {
    const double u = k < static_cast<int>(controls.size()) ? controls[static_cast<std::size_t>(k)]
                                                           : PursuitIncrement(drive, pp);
    const double before = drive.state().delta;
    drive.Step(u);
    w.push_back(drive.state().delta - before);  // the increment after clamping
    push_state(drive.state());
  }
  return w;
}

int StepsOf(const std::vector<double>& w) { return (static_cast<int>(w.size()) - 4) / LaneOcp::kStride; }

std::vector<double> Controls(const std::vector<double>& w, int from) {
  std::vector<double> u;
  for (int k = from; k < StepsOf(w); ++k) u.push_back(w[static_cast<std::size_t>(LaneOcp::Var(k, LaneOcp::kU))]);
  return u;
}

solvers::IpoptOptions IpoptOptionsOf(const MpcConfig& c, const RunControl& control) {
  solvers::IpoptOptions o;
  o.max_iterations = c.max_iterations;
  o.max_cpu_s = c.time_limit_s;
  o.max_wall_s = c.time_limit_s;
  o.tolerance = c.tolerance;
  o.acceptable_tolerance = std::max(1e-6, c.tolerance);
  o.exact_hessian = c.exact_hessian;
  o.cancel = control.cancel;
  return o;
}

solvers::LaneOcpSetup SetupOf(const MpcProblem& p, const MpcConfig& c, int steps,
                              const sim::EnvState& start, int t0) {
  solvers::LaneOcpSetup s;
  s.track = p.track;
  s.env = p.env;
  s.steps = steps;
  s.start = StateOf(start);
  s.start_hint = start.proj_index;
  s.t0 = t0;
  s.objective = c.objective == MpcObjective::kReward ? solvers::OcpObjective::kReward
                                                     : solvers::OcpObjective::kTracking;
  s.weights = {c.w_d, c.w_psi, c.w_ddelta};
  s.reward = p.objective_reward.get();
  s.reward_scale = c.reward_scale;
  s.lane_margin = c.lane_margin;
  return s;
}

void Account(MpcResult& r, const NlpSolution& sol) {
  r.iterations += sol.iterations;
  r.solve_s += sol.solve_s;
  r.solves += 1;
  r.status_counts[static_cast<std::size_t>(sol.status)] += 1;
  if (r.solves == 1 || solvers::Severity(sol.status) > solvers::Severity(r.status)) {
    r.status = sol.status;
    r.reason = sol.reason;
  }
}

// Solves, then re-anchors the lane model on the solution and re-solves (warm) while some
// node's foot point lies more than `anchor_tolerance` from its anchor.
NlpSolution SolveAnchored(LaneOcp& ocp, const MpcConfig& c, solvers::IpoptOptions opts,
                          const NlpSolution* warm, MpcResult& r, int rounds) {
  ocp.AnchorTo(ocp.guess());
  opts.warm_start = warm != nullptr;
  if (warm != nullptr) opts.mu_init = 1e-4;
  NlpSolution sol = solvers::SolveWithIpopt(ocp, opts, warm);
  Account(r, sol);
  for (int round = 0; round < rounds; ++round) {
    if (sol.x.empty() || !solvers::Converged(sol.status)) break;
    if (ocp.AnchorDistance(sol.x) <= c.anchor_tolerance) break;
    ocp.SetGuess(sol.x);
    ocp.AnchorTo(sol.x);
    opts.warm_start = true;
    opts.mu_init = 1e-4;
    NlpSolution next = solvers::SolveWithIpopt(ocp, opts, &sol);
    r.anchor_rounds += 1;
    // The re-solve's status replaces the first one's (it is the reported solution).
    r.iterations += next.iterations;
    r.solve_s += next.solve_s;
    r.solves += 1;
    r.status_counts[static_cast<std::size_t>(next.status)] += 1;
    r.status = next.status;
    r.reason = next.reason;
    sol = std::move(next);
  }
  return sol;
}

MpcResult SolveFull(const MpcProblem& p, const MpcConfig& c, const RunControl& control) {
  MpcResult r;
  const sim::LaneEnv env(p.track, p.env);
  const std::vector<double> guess = RollOutGuess(env, p.env.max_steps, {});
  const int steps = StepsOf(guess);
  r.horizon_steps = steps;
  LaneOcp ocp(SetupOf(p, c, steps, env.state(), 0));
  ocp.SetGuess(guess);
  const NlpSolution sol = SolveAnchored(ocp, c, IpoptOptionsOf(c, control), nullptr, r,
                                        c.anchor_rounds);
  const std::vector<double>& w = sol.x.empty() ? guess : sol.x;
  r.objective = ocp.ObjectiveValue(w);
  r.lane_model_error_m = ocp.MaxOffsetError(w);
  r.max_violation = sol.max_violation;
  // Re-simulate the controls on the real track.
  ContinuousDrive drive(env);
  ReturnMeter meter(p.candidates);
  for (double u : Controls(w, 0)) {
    if (drive.truncated() || drive.left_lane()) break;
    drive.Step(u);
    meter.Add(drive);
    r.trajectory.push_back(Row(drive, u));
  }
  r.steps = drive.state().t;
  r.left_lane = drive.left_lane();
  r.steps_in_lane = r.left_lane ? drive.steps_in_lane() : r.steps;
  r.returns = meter.Take();
  return r;
}

// Shifts a solution's multipliers one stage forward into a problem of `steps` steps
// (the last stage repeats), for the receding horizon's warm start.
NlpSolution ShiftMultipliers(const NlpSolution& prev, int prev_steps, int steps) {
  NlpSolution w;
  if (prev.lambda.empty() || prev.z_lo.empty()) return w;
  const int n = LaneOcp::kStride * steps + 4;
  w.z_lo.resize(static_cast<std::size_t>(n));
  w.z_hi.resize(static_cast<std::size_t>(n));
  for (int k = 0; k <= steps; ++k) {
    for (int cmp = 0; cmp < LaneOcp::kStride; ++cmp) {
      if (k == steps && cmp == LaneOcp::kU) break;
      int src_k = std::min(k + 1, prev_steps);
      if (cmp == LaneOcp::kU) src_k = std::min(k + 1, prev_steps - 1);
      const auto src = static_cast<std::size_t>(LaneOcp::kStride * src_k + cmp);
      const auto dst = static_cast<std::size_t>(LaneOcp::kStride * k + cmp);
      w.z_lo[dst] = prev.z_lo[src];
      w.z_hi[dst] = prev.z_hi[src];
    }
  }
  w.lambda.resize(static_cast<std::size_t>(5 * steps));
  for (int k = 0; k < steps; ++k) {
    const int src = std::min(k + 1, prev_steps - 1);
    for (int i = 0; i < 4; ++i) w.lambda[static_cast<std::size_t>(4 * k + i)] = prev.lambda[static_cast<std::size_t>(4 * src + i)];
  }
  for (int k = 1; k <= steps; ++k) {
    const int src = std::min(k + 1, prev_steps);
    w.lambda[static_cast<std::size_t>(4 * steps + k - 1)] = prev.lambda[static_cast<std::size_t>(4 * prev_steps + src - 1)];
  }
  return w;
}

Result<MpcResult> SolveReceding(const MpcProblem& p, const MpcConfig& c,
                                const RunControl& control) {
  MpcResult r;
  const sim::LaneEnv env(p.track, p.env);
  ContinuousDrive drive(env);
  ReturnMeter meter(p.candidates);
  const PurePursuitPolicy pp;
  const solvers::IpoptOptions opts = IpoptOptionsOf(c, control);
  NlpSolution prev;
  int prev_steps = 0;
  r.horizon_steps = StepsOf(RollOutGuess(env, p.env.max_steps, {}));
  while (!drive.truncated() && !drive.left_lane()) {
    if (control.Cancelled()) return MakeError(ErrorKind::kCancelled, "cancelled", "MPC cancelled");
    const int t = drive.state().t;
    const std::vector<double> guess =
        RollOutGuess(drive.env(), std::min(c.horizon, p.env.max_steps - t),
                     prev.x.empty() ? std::vector<double>{} : Controls(prev.x, 1));
    const int steps = StepsOf(guess);
    if (steps < 1) break;
    LaneOcp ocp(SetupOf(p, c, steps, drive.state(), t));
    ocp.SetGuess(guess);
    const NlpSolution warm = prev_steps > 0 ? ShiftMultipliers(prev, prev_steps, steps) : NlpSolution{};
    NlpSolution sol = SolveAnchored(ocp, c, opts, warm.lambda.empty() ? nullptr : &warm, r, 1);
    r.max_step_solve_s = std::max(r.max_step_solve_s, sol.solve_s);
    double u;
    if (!sol.x.empty() && std::isfinite(sol.x[LaneOcp::Var(0, LaneOcp::kU)])) {
      u = sol.x[LaneOcp::Var(0, LaneOcp::kU)];
      prev = std::move(sol);
      prev_steps = steps;
    } else {
      u = PursuitIncrement(drive, pp);
      r.fallback_steps += 1;
      prev = NlpSolution{};
      prev_steps = 0;
    }
    if (c.quantize) {
      const int a = sim::NearestSteeringAction(drive.state().delta, drive.state().delta + u, p.env);
      u = sim::kActionSign[static_cast<std::size_t>(a)] * p.env.steer_step;
    }
    drive.Step(u);
    meter.Add(drive);
    r.trajectory.push_back(Row(drive, u));
    control.Progress(static_cast<double>(drive.state().t) / std::max(r.horizon_steps, 1));
  }
  r.steps = drive.state().t;
  r.left_lane = drive.left_lane();
  r.steps_in_lane = r.left_lane ? drive.steps_in_lane() : r.steps;
  r.returns = meter.Take();
  return r;
}

}  // namespace

Result<MpcResult> SolveMpc(const MpcProblem& problem, const MpcConfig& config,
                           const RunControl& control) {
  RA_TRY(config.Validate());
  RA_TRY(problem.env.Validate());
  if (problem.track == nullptr || problem.track->size() < 2) {
    return MakeError(ErrorKind::kInvalidArgument, "no_track", "the MPC needs a track");
  }
  if (config.objective == MpcObjective::kReward && problem.objective_reward == nullptr) {
    return MakeError(ErrorKind::kInvalidArgument, "missing_reward",
                     "objective \"reward\" needs a reward spec to maximise");
  }
  const Clock::time_point start = Clock::now();
  Result<MpcResult> r = config.mode == MpcMode::kFull ? Result<MpcResult>(SolveFull(problem, config, control))
                                                      : SolveReceding(problem, config, control);
  if (r) {
    r->tracking_cost = TrackingCost(r->trajectory, r->horizon_steps, config.w_d, config.w_psi,
                                    problem.env.lane_half_width);
    r->wall_s = std::chrono::duration<double>(Clock::now() - start).count();
  }
  return r;
}

nlohmann::json ToJson(const MpcResult& r, bool trajectory) {
  nlohmann::json returns = nlohmann::json::object();
  for (const auto& [name, value] : r.returns) returns[name] = value;
  nlohmann::json counts = nlohmann::json::object();
  for (std::size_t i = 0; i < r.status_counts.size(); ++i) {
    if (r.status_counts[i] > 0) {
      counts[std::string(solvers::SolveStatusName(static_cast<SolveStatus>(i)))] = r.status_counts[i];
    }
  }
  nlohmann::json j = {{"status", solvers::SolveStatusName(r.status)},
                      {"reason", r.reason},
                      {"iterations", r.iterations},
                      {"solves", r.solves},
                      {"solve_s", r.solve_s},
                      {"wall_s", r.wall_s},
                      {"objective", r.objective},
                      {"tracking_cost", r.tracking_cost},
                      {"horizon_steps", r.horizon_steps},
                      {"steps", r.steps},
                      {"steps_in_lane", r.steps_in_lane},
                      {"left_lane", r.left_lane},
                      {"lane_model_error_m", r.lane_model_error_m},
                      {"max_violation", r.max_violation},
                      {"anchor_rounds", r.anchor_rounds},
                      {"max_step_solve_s", r.max_step_solve_s},
                      {"fallback_steps", r.fallback_steps},
                      {"status_counts", counts},
                      {"returns", returns}};
  if (trajectory) {
    nlohmann::json rows = nlohmann::json::array();
    for (const MpcStep& s : r.trajectory) {
      rows.push_back({{"t", s.t}, {"x", s.x}, {"y", s.y}, {"s", s.s}, {"d", s.d},
                      {"psi", s.psi}, {"delta", s.delta}, {"ddelta", s.ddelta}});
    }
    j["trajectory"] = std::move(rows);
  }
  return j;
}

std::string MpcTrajectoryToCsv(const std::vector<MpcStep>& trajectory) {
  std::string out = "t,x,y,s,d,psi,delta,ddelta\n";
  for (const MpcStep& r : trajectory) {
    out += fmt::format("{},{:.6f},{:.6f},{:.4f},{:.6f},{:.6f},{:.6f},{:.6f}\n", r.t, r.x, r.y,
                       r.s, r.d, r.psi, r.delta, r.ddelta);
  }
  return out;
}

}  // namespace ra::baselines
