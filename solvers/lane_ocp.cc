#include "solvers/lane_ocp.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <utility>

#include "common/check.h"
#include "reward/step_vars.h"
#include "sim/bicycle.h"
#include "solvers/jet.h"
#include "solvers/jet_reward_ops.h"

namespace ra::solvers {
namespace {

using RVar = reward::Var;

// Maps (row, col) of the Hessian's lower triangle to a slot, merging duplicates.
class HessianSlots {
 public:
  int Slot(int i, int j) {
    const std::pair<int, int> key{std::max(i, j), std::min(i, j)};
    auto [it, inserted] = slots_.try_emplace(key, static_cast<int>(entries_.size()));
    if (inserted) entries_.push_back({key.first, key.second});
    return it->second;
  }
  // Slots of the packed lower triangle over `vars[0..n)`, appended to `out`.
  void Block(const int* vars, int n, std::vector<int>& out) {
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j <= i; ++j) out.push_back(Slot(vars[i], vars[j]));
    }
  }
  std::vector<SparseEntry> Take() { return std::move(entries_); }

 private:
  std::map<std::pair<int, int>, int> slots_;
  std::vector<SparseEntry> entries_;
};

bool AllFinite(const double* v, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(v[i])) return false;
  }
  return true;
}

// The next (x, y, θ) from node k's position and heading with steering δ_{k+1}.
template <class S>
sim::BicycleState<S> Propagate(const S& x, const S& y, const S& theta, const S& delta,
                               const sim::BicycleParams& p) {
  return sim::BicycleStep(sim::BicycleState<S>{x, y, theta}, delta, p);
}

}  // namespace

LaneOcp::LaneOcp(LaneOcpSetup setup) : setup_(std::move(setup)) {
  RA_CHECK(setup_.track != nullptr);
  RA_CHECK_GE(setup_.steps, 1);
  RA_CHECK(setup_.objective != OcpObjective::kReward || setup_.reward != nullptr);
  const sim::EnvConfig& e = setup_.env;
  bike_ = {e.speed, e.lf, e.lr, e.dt};
  if (setup_.objective == OcpObjective::kReward) {
    needs_look_ = (setup_.reward->InLaneVariables() & reward::kLookMask) != 0;
  }
  const int nodes = setup_.steps + 1;
  anchors_.resize(static_cast<std::size_t>(nodes));
  if (needs_look_) looks_.resize(static_cast<std::size_t>(nodes) * 8);
  guess_.assign(static_cast<std::size_t>(NumVariables()), 0.0);
  BuildStructure();
}

void LaneOcp::BuildStructure() {
  const int n = setup_.steps;
  // Jacobian, in the order Jacobian() fills it.
  jac_.clear();
  for (int k = 0; k < n; ++k) {
    const int r = 4 * k;
    for (int c : {Var(k + 1, kX), Var(k, kX), Var(k, kTheta), Var(k + 1, kDelta)}) jac_.push_back({r, c});
    for (int c : {Var(k + 1, kY), Var(k, kY), Var(k, kTheta), Var(k + 1, kDelta)}) jac_.push_back({r + 1, c});
    for (int c : {Var(k + 1, kTheta), Var(k, kTheta), Var(k + 1, kDelta)}) jac_.push_back({r + 2, c});
    for (int c : {Var(k + 1, kDelta), Var(k, kDelta), Var(k, kU)}) jac_.push_back({r + 3, c});
  }
  for (int k = 1; k <= n; ++k) {
    jac_.push_back({4 * n + k - 1, Var(k, kX)});
    jac_.push_back({4 * n + k - 1, Var(k, kY)});
  }
  // Hessian blocks.
  HessianSlots slots;
  dyn_slots_.clear();
  lane_slots_.clear();
  obj_slots_.clear();
  u_slots_.clear();
  for (int k = 0; k < n; ++k) {
    const int vars[2] = {Var(k, kTheta), Var(k + 1, kDelta)};
    slots.Block(vars, 2, dyn_slots_);
    u_slots_.push_back(slots.Slot(Var(k, kU), Var(k, kU)));
  }
  for (int k = 1; k <= n; ++k) {
    const int lane[2] = {Var(k, kX), Var(k, kY)};
    slots.Block(lane, 2, lane_slots_);
    int vars[7];
    ObjectiveVars(k, vars);
    slots.Block(vars, ObjectiveInputs(), obj_slots_);
  }
  hess_ = slots.Take();
}

void LaneOcp::ObjectiveVars(int k, int* vars) const {
  if (setup_.objective == OcpObjective::kTracking) {
    vars[0] = Var(k, kX);
    vars[1] = Var(k, kY);
    vars[2] = Var(k, kTheta);
    return;
  }
  const int v[7] = {Var(k - 1, kX), Var(k - 1, kY), Var(k, kX),    Var(k, kY),
                    Var(k, kTheta), Var(k, kDelta), Var(k - 1, kU)};
  std::copy(v, v + 7, vars);
}

void LaneOcp::SetAnchor(int k, double s) {
  const sim::Track& track = *setup_.track;
  const int i = std::clamp(static_cast<int>(std::lround(s / track.spacing())), 0, track.size() - 1);
  const sim::TrackPoint& p = track.point(i);
  Anchor& a = anchors_[static_cast<std::size_t>(k)];
  a = {p.x, p.y, p.theta, std::cos(p.theta), std::sin(p.theta), p.kappa, i * track.spacing()};
  if (!needs_look_) return;
  for (int j = 0; j < 8; ++j) {
    const sim::TrackPoint q = track.At(a.s + (j + 1) * setup_.env.lookahead);
    looks_[static_cast<std::size_t>(8 * k + j)] = {q.x, q.y, std::cos(q.theta), std::sin(q.theta)};
  }
}

void LaneOcp::AnchorTo(const std::vector<double>& w) {
  RA_CHECK_EQ(static_cast<int>(w.size()), NumVariables());
  const sim::Track& track = *setup_.track;
  int hint = setup_.start_hint;
  for (int k = 0; k <= setup_.steps; ++k) {
    const sim::Projection p = track.Project(w[static_cast<std::size_t>(Var(k, kX))],
                                            w[static_cast<std::size_t>(Var(k, kY))], hint);
    hint = p.index;
    SetAnchor(k, p.s);
  }
}

double LaneOcp::AnchorDistance(const std::vector<double>& w) const {
  RA_CHECK_EQ(static_cast<int>(w.size()), NumVariables());
  const sim::Track& track = *setup_.track;
  double moved = 0;
  int hint = setup_.start_hint;
  for (int k = 0; k <= setup_.steps; ++k) {
    const sim::Projection p = track.Project(w[static_cast<std::size_t>(Var(k, kX))],
                                            w[static_cast<std::size_t>(Var(k, kY))], hint);
    hint = p.index;
    moved = std::max(moved, std::abs(p.s - anchors_[static_cast<std::size_t>(k)].s));
  }
  return moved;
}

void LaneOcp::SetGuess(std::vector<double> w) {
  RA_CHECK_EQ(static_cast<int>(w.size()), NumVariables());
  guess_ = std::move(w);
  guess_[Var(0, kX)] = setup_.start.x;
  guess_[Var(0, kY)] = setup_.start.y;
  guess_[Var(0, kTheta)] = setup_.start.theta;
  guess_[Var(0, kDelta)] = setup_.start.delta;
}

void LaneOcp::StartingPoint(double* x) const { std::copy(guess_.begin(), guess_.end(), x); }

void LaneOcp::Bounds(double* x_lo, double* x_hi, double* g_lo, double* g_hi) const {
  const sim::EnvConfig& e = setup_.env;
  const int n = setup_.steps;
  for (int k = 0; k <= n; ++k) {
    for (Component c : {kX, kY, kTheta}) {
      x_lo[Var(k, c)] = -kInfinity;
      x_hi[Var(k, c)] = kInfinity;
    }
    x_lo[Var(k, kDelta)] = -e.delta_max;
    x_hi[Var(k, kDelta)] = e.delta_max;
    if (k < n) {
      x_lo[Var(k, kU)] = -e.steer_step;
      x_hi[Var(k, kU)] = e.steer_step;
    }
  }
  const OcpState& s0 = setup_.start;
  const double start[4] = {s0.x, s0.y, s0.theta, s0.delta};
  for (int c = 0; c < 4; ++c) x_lo[c] = x_hi[c] = start[c];
  for (int r = 0; r < 4 * n; ++r) g_lo[r] = g_hi[r] = 0.0;
  const double w = e.lane_half_width - setup_.lane_margin;
  for (int k = 1; k <= n; ++k) {
    g_lo[4 * n + k - 1] = -w;
    g_hi[4 * n + k - 1] = w;
  }
}

template <class S>
S LaneOcp::TrackingTerm(int k, const S& x, const S& y, const S& theta) const {
  const Anchor& an = anchors_[static_cast<std::size_t>(k)];
  const FramePoint<S> f = ToFrame(an, x, y);
  const S psi = theta - an.theta - f.phi;
  return setup_.weights.d * (f.d * f.d) + setup_.weights.psi * (psi * psi);
}

// in = (x_{k−1}, y_{k−1}, x_k, y_k, θ_k, δ_k, u_{k−1}).
template <class S>
S LaneOcp::RewardTerm(int k, const S* in) const {
  using std::atan2;
  using std::cos;
  using std::sin;
  const sim::EnvConfig& e = setup_.env;
  const Anchor& an = anchors_[static_cast<std::size_t>(k)];
  const Anchor& prev = anchors_[static_cast<std::size_t>(k - 1)];
  const FramePoint<S> f = ToFrame(an, in[2], in[3]);
  const FramePoint<S> fp = ToFrame(prev, in[0], in[1]);
  const S beta = sim::SideSlip(in[5], bike_);
  std::array<S, reward::kNumVars> v;
  v.fill(S(0.0));
  auto set = [&v](RVar var, const S& value) { v[static_cast<std::size_t>(var)] = value; };
  set(RVar::kD, f.d);
  set(RVar::kPsi, in[4] - an.theta - f.phi);
  set(RVar::kV, S(e.speed));
  set(RVar::kVx, e.speed * cos(beta));
  set(RVar::kVy, e.speed * sin(beta));
  set(RVar::kDelta, in[5]);
  set(RVar::kDdelta, in[6]);
  set(RVar::kKappa, S(an.kappa));
  set(RVar::kProgress, (an.s + f.ds) - (prev.s + fp.ds));
  set(RVar::kT, S(static_cast<double>(setup_.t0 + k)));
  set(RVar::kW, S(e.lane_half_width));
  if (needs_look_) {
    const S ct = cos(in[4]), st = sin(in[4]);
    for (int j = 0; j < 8; ++j) {
      const Look& L = looks_[static_cast<std::size_t>(8 * k + j)];
      // The target slides with the foot point: P = P(s_anchor + jΔ) + Δs · tangent.
      const S dx = (L.x - in[2]) + f.ds * L.cos_t, dy = (L.y - in[3]) + f.ds * L.sin_t;
      set(static_cast<RVar>(static_cast<int>(RVar::kLook1) + j),
          atan2(dy * ct - dx * st, dx * ct + dy * st));
    }
  }
  return setup_.reward->EvaluateInLane<S>(v);
}

NodeGeometry LaneOcp::Geometry(const std::vector<double>& w, int k) const {
  const Anchor& an = anchors_[static_cast<std::size_t>(k)];
  const FramePoint<double> f = ToFrame(an, w[static_cast<std::size_t>(Var(k, kX))],
                                       w[static_cast<std::size_t>(Var(k, kY))]);
  return {f.d, w[static_cast<std::size_t>(Var(k, kTheta))] - an.theta - f.phi, an.s + f.ds};
}

double LaneOcp::MaxOffsetError(const std::vector<double>& w) const {
  const sim::Track& track = *setup_.track;
  double err = 0;
  int hint = setup_.start_hint;
  for (int k = 0; k <= setup_.steps; ++k) {
    const double x = w[static_cast<std::size_t>(Var(k, kX))], y = w[static_cast<std::size_t>(Var(k, kY))];
    const sim::Projection p = track.Project(x, y, hint);
    hint = p.index;
    err = std::max(err, std::abs(p.d - Geometry(w, k).d));
  }
  return err;
}

double LaneOcp::ObjectiveValue(const std::vector<double>& w) {
  double f = 0;
  Objective(w.data(), &f);
  if (setup_.objective == OcpObjective::kReward) {
    double u2 = 0;
    for (int k = 0; k < setup_.steps; ++k) u2 += w[static_cast<std::size_t>(Var(k, kU))] * w[static_cast<std::size_t>(Var(k, kU))];
    return -(f - setup_.weights.ddelta * u2) / setup_.reward_scale;
  }
  return f;
}

bool LaneOcp::Objective(const double* x, double* f) {
  double sum = 0;
  for (int k = 1; k <= setup_.steps; ++k) {
    const double u = x[Var(k - 1, kU)];
    sum += setup_.weights.ddelta * u * u;
    if (setup_.objective == OcpObjective::kTracking) {
      sum += TrackingTerm<double>(k, x[Var(k, kX)], x[Var(k, kY)], x[Var(k, kTheta)]);
    } else {
      int vars[7];
      ObjectiveVars(k, vars);
      double in[7];
      for (int i = 0; i < 7; ++i) in[i] = x[vars[i]];
      sum -= setup_.reward_scale * RewardTerm<double>(k, in);
    }
  }
  *f = sum;
  return std::isfinite(sum);
}

bool LaneOcp::Gradient(const double* x, double* grad) {
  std::fill(grad, grad + NumVariables(), 0.0);
  for (int k = 1; k <= setup_.steps; ++k) {
    grad[Var(k - 1, kU)] += 2.0 * setup_.weights.ddelta * x[Var(k - 1, kU)];
    int vars[7];
    ObjectiveVars(k, vars);
    if (setup_.objective == OcpObjective::kTracking) {
      using J = Jet<3>;
      const J t = TrackingTerm<J>(k, J::Variable(x[vars[0]], 0), J::Variable(x[vars[1]], 1),
                                  J::Variable(x[vars[2]], 2));
      for (int i = 0; i < 3; ++i) grad[vars[i]] += t.g[static_cast<std::size_t>(i)];
    } else {
      using J = Jet<7>;
      J in[7];
      for (int i = 0; i < 7; ++i) in[i] = J::Variable(x[vars[i]], i);
      const J r = RewardTerm<J>(k, in);
      for (int i = 0; i < 7; ++i) grad[vars[i]] -= setup_.reward_scale * r.g[static_cast<std::size_t>(i)];
    }
  }
  return AllFinite(grad, static_cast<std::size_t>(NumVariables()));
}

bool LaneOcp::Constraints(const double* x, double* g) {
  const int n = setup_.steps;
  for (int k = 0; k < n; ++k) {
    const sim::BicycleState<double> next =
        Propagate(x[Var(k, kX)], x[Var(k, kY)], x[Var(k, kTheta)], x[Var(k + 1, kDelta)], bike_);
    g[4 * k + 0] = x[Var(k + 1, kX)] - next.x;
    g[4 * k + 1] = x[Var(k + 1, kY)] - next.y;
    g[4 * k + 2] = x[Var(k + 1, kTheta)] - next.theta;
    g[4 * k + 3] = x[Var(k + 1, kDelta)] - x[Var(k, kDelta)] - x[Var(k, kU)];
  }
  for (int k = 1; k <= n; ++k) {
    g[4 * n + k - 1] =
        LateralOffset(anchors_[static_cast<std::size_t>(k)], x[Var(k, kX)], x[Var(k, kY)]);
  }
  return AllFinite(g, static_cast<std::size_t>(NumConstraints()));
}

bool LaneOcp::Jacobian(const double* x, double* values) {
  using J = Jet<2>;
  const int n = setup_.steps;
  double* v = values;
  for (int k = 0; k < n; ++k) {
    const sim::BicycleState<J> next =
        Propagate(J(x[Var(k, kX)]), J(x[Var(k, kY)]), J::Variable(x[Var(k, kTheta)], 0),
                  J::Variable(x[Var(k + 1, kDelta)], 1), bike_);
    *v++ = 1.0; *v++ = -1.0; *v++ = -next.x.g[0]; *v++ = -next.x.g[1];
    *v++ = 1.0; *v++ = -1.0; *v++ = -next.y.g[0]; *v++ = -next.y.g[1];
    *v++ = 1.0; *v++ = -next.theta.g[0]; *v++ = -next.theta.g[1];
    *v++ = 1.0; *v++ = -1.0; *v++ = -1.0;
  }
  for (int k = 1; k <= n; ++k) {
    const J d = LateralOffset(anchors_[static_cast<std::size_t>(k)], J::Variable(x[Var(k, kX)], 0),
                              J::Variable(x[Var(k, kY)], 1));
    *v++ = d.g[0];
    *v++ = d.g[1];
  }
  return AllFinite(values, jac_.size());
}

bool LaneOcp::Hessian(const double* x, double sigma, const double* lambda, double* values) {
  using J2 = Jet<2>;
  std::fill(values, values + hess_.size(), 0.0);
  const int n = setup_.steps;
  for (int k = 0; k < n; ++k) {
    const sim::BicycleState<J2> next =
        Propagate(J2(x[Var(k, kX)]), J2(x[Var(k, kY)]), J2::Variable(x[Var(k, kTheta)], 0),
                  J2::Variable(x[Var(k + 1, kDelta)], 1), bike_);
    const double lx = lambda[4 * k], ly = lambda[4 * k + 1], lt = lambda[4 * k + 2];
    const int* s = &dyn_slots_[static_cast<std::size_t>(3 * k)];
    for (int e = 0; e < 3; ++e) {
      values[s[e]] -= lx * next.x.h[static_cast<std::size_t>(e)] +
                      ly * next.y.h[static_cast<std::size_t>(e)] +
                      lt * next.theta.h[static_cast<std::size_t>(e)];
    }
    values[u_slots_[static_cast<std::size_t>(k)]] += sigma * 2.0 * setup_.weights.ddelta;
  }
  const int kh = ObjectiveInputs() * (ObjectiveInputs() + 1) / 2;
  for (int k = 1; k <= n; ++k) {
    const J2 d = LateralOffset(anchors_[static_cast<std::size_t>(k)], J2::Variable(x[Var(k, kX)], 0),
                               J2::Variable(x[Var(k, kY)], 1));
    const double ll = lambda[4 * n + k - 1];
    const int* ls = &lane_slots_[static_cast<std::size_t>(3 * (k - 1))];
    for (int e = 0; e < 3; ++e) values[ls[e]] += ll * d.h[static_cast<std::size_t>(e)];
    const int* os = &obj_slots_[static_cast<std::size_t>(kh * (k - 1))];
    int vars[7];
    ObjectiveVars(k, vars);
    if (setup_.objective == OcpObjective::kTracking) {
      using J = Jet<3>;
      const J t = TrackingTerm<J>(k, J::Variable(x[vars[0]], 0), J::Variable(x[vars[1]], 1),
                                  J::Variable(x[vars[2]], 2));
      for (int e = 0; e < kh; ++e) values[os[e]] += sigma * t.h[static_cast<std::size_t>(e)];
    } else {
      using J = Jet<7>;
      J in[7];
      for (int i = 0; i < 7; ++i) in[i] = J::Variable(x[vars[i]], i);
      const J r = RewardTerm<J>(k, in);
      for (int e = 0; e < kh; ++e) {
        values[os[e]] -= sigma * setup_.reward_scale * r.h[static_cast<std::size_t>(e)];
      }
    }
  }
  return AllFinite(values, hess_.size());
}

}  // namespace ra::solvers
