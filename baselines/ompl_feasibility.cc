#include "baselines/ompl_feasibility.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <mutex>

#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/goals/GoalRegion.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/control/ControlSampler.h>
#include <ompl/control/PathControl.h>
#include <ompl/control/PlannerData.h>
#include <ompl/control/SpaceInformation.h>
#include <ompl/control/StatePropagator.h>
#include <ompl/control/planners/sst/SST.h>
#include <ompl/control/spaces/RealVectorControlSpace.h>
#include <ompl/datastructures/NearestNeighborsLinear.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include "common/json_reader.h"
#include "common/rng.h"
#include "sim/bicycle.h"
#include "sim/lane_env.h"

namespace ra::baselines {
namespace {

namespace ob = ompl::base;
namespace oc = ompl::control;
using Vec = ob::RealVectorStateSpace::StateType;
using Ctl = oc::RealVectorControlSpace::ControlType;

enum Dim { kX = 0, kY = 1, kTheta = 2, kDelta = 3, kS = 4 };

// OMPL's process-wide setup: silent console, fixed seed for any RNG we do not replace.
void InitOmplOnce() {
  static std::once_flag once;
  std::call_once(once, [] {
    ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
    ompl::RNG::setSeed(12345);
  });
}

struct World {
  std::shared_ptr<const sim::Track> track;
  sim::EnvConfig env;
  sim::BicycleParams bike;
  double distance;
  double sample_end;  // arc length up to which states are sampled, m
};

int HintOf(const World& w, double s) {
  return std::clamp(static_cast<int>(s / w.track->spacing()), 0, w.track->size() - 2);
}

class Propagator : public oc::StatePropagator {
 public:
  Propagator(const oc::SpaceInformationPtr& si, const World& w) : oc::StatePropagator(si), w_(w) {}
  void propagate(const ob::State* from, const oc::Control* control, double duration,
                 ob::State* to) const override {
    const double* a = from->as<Vec>()->values;
    double* b = to->as<Vec>()->values;
    const double u = control->as<Ctl>()->values[0];
    sim::BicycleState<double> s{a[kX], a[kY], a[kTheta]};
    double delta = a[kDelta];
    const int steps = std::max(1, static_cast<int>(std::lround(duration / w_.env.dt)));
    for (int i = 0; i < steps; ++i) {
      delta = std::clamp(delta + u, -w_.env.delta_max, w_.env.delta_max);
      s = sim::BicycleStep(s, delta, w_.bike);
    }
    const sim::Projection p = w_.track->Project(s.x, s.y, HintOf(w_, a[kS]));
    b[kX] = s.x;
    b[kY] = s.y;
    b[kTheta] = s.theta;
    b[kDelta] = delta;
    b[kS] = p.s;
  }

 private:
  const World& w_;
};

// States on the lane: s uniform up to the goal (a fraction at its end), d uniform in the
// lane, heading near the tangent.
class LaneSampler : public ob::StateSampler {
 public:
  LaneSampler(const ob::StateSpace* space, const World& w, std::uint64_t seed, double goal_bias)
      : ob::StateSampler(space), w_(w), rng_(seed), goal_bias_(goal_bias) {}
  void sampleUniform(ob::State* state) override {
    const double lo = rng_.Uniform() < goal_bias_ ? std::max(0.0, w_.distance - 5.0) : 0.0;
    Place(state, rng_.Uniform(lo, w_.sample_end), rng_.Uniform(-1, 1) * w_.env.lane_half_width,
          rng_.Uniform(-0.3, 0.3), rng_.Uniform(-1, 1) * w_.env.delta_max);
  }
  void sampleUniformNear(ob::State* state, const ob::State* near, double distance) override {
    const double* n = near->as<Vec>()->values;
    Place(state, n[kS] + rng_.Uniform(-distance, distance),
          w_.track->Project(n[kX], n[kY], HintOf(w_, n[kS])).d + rng_.Uniform(-distance, distance),
          rng_.Uniform(-0.3, 0.3), std::clamp(n[kDelta] + rng_.Uniform(-0.1, 0.1), -w_.env.delta_max, w_.env.delta_max));
  }
  void sampleGaussian(ob::State* state, const ob::State* mean, double stddev) override {
    sampleUniformNear(state, mean, stddev);
  }

 private:
  void Place(ob::State* state, double s, double d, double psi, double delta) {
    s = std::clamp(s, 0.0, w_.sample_end);
    const sim::TrackPoint p = w_.track->At(s);
    double* v = state->as<Vec>()->values;
    v[kX] = p.x - std::sin(p.theta) * d;
    v[kY] = p.y + std::cos(p.theta) * d;
    v[kTheta] = p.theta + psi;
    v[kDelta] = delta;
    v[kS] = s;
  }
  const World& w_;
  Rng rng_;
  double goal_bias_;
};

class SteeringSampler : public oc::ControlSampler {
 public:
  SteeringSampler(const oc::ControlSpace* space, double step, std::uint64_t seed)
      : oc::ControlSampler(space), step_(step), rng_(seed) {}
  void sample(oc::Control* control) override {
    control->as<Ctl>()->values[0] = rng_.Uniform(-step_, step_);
  }
  unsigned int sampleStepCount(unsigned int min_steps, unsigned int max_steps) override {
    return min_steps + rng_.Below(max_steps - min_steps + 1);
  }

 private:
  double step_;
  Rng rng_;
};

class ReachDistance : public ob::GoalRegion {
 public:
  ReachDistance(const ob::SpaceInformationPtr& si, double distance)
      : ob::GoalRegion(si), distance_(distance) {
    setThreshold(1e-9);  // OMPL tests distanceGoal < threshold (strict)
  }
  double distanceGoal(const ob::State* st) const override {
    const double gap = std::max(0.0, distance_ - st->as<Vec>()->values[kS]);
    if (gap == 0.0) reached_ = true;  // SST only tests states it keeps (valid ones)
    return gap;
  }
  // SST 1.5 hands its path to the problem definition only when solve() returns, so
  // "stop at the first solution" watches the goal test instead.
  bool reached() const { return reached_; }

 private:
  double distance_;
  mutable bool reached_ = false;
};

// SST whose RNG (control durations, pruning) is reseeded for each problem.
class SeededSst : public oc::SST {
 public:
  SeededSst(const oc::SpaceInformationPtr& si, std::uint32_t seed) : oc::SST(si) {
    rng_.setLocalSeed(seed);
  }
};

std::shared_ptr<ob::RealVectorStateSpace> MakeSpace(const World& w) {
  auto space = std::make_shared<ob::RealVectorStateSpace>(5);
  ob::RealVectorBounds b(5);
  double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300, t0 = 1e300, t1 = -1e300;
  for (const sim::TrackPoint& p : w.track->points()) {
    x0 = std::min(x0, p.x); x1 = std::max(x1, p.x);
    y0 = std::min(y0, p.y); y1 = std::max(y1, p.y);
    t0 = std::min(t0, p.theta); t1 = std::max(t1, p.theta);
  }
  const double pad = w.env.lane_half_width + 5.0;
  b.setLow(kX, x0 - pad); b.setHigh(kX, x1 + pad);
  b.setLow(kY, y0 - pad); b.setHigh(kY, y1 + pad);
  b.setLow(kTheta, t0 - 3.2); b.setHigh(kTheta, t1 + 3.2);
  b.setLow(kDelta, -w.env.delta_max); b.setHigh(kDelta, w.env.delta_max);
  b.setLow(kS, 0.0); b.setHigh(kS, w.track->length());
  space->setBounds(b);
  return space;
}

FeasibilityResult Plan(const World& w, const FeasibilityConfig& c) {
  FeasibilityResult out;
  auto space = MakeSpace(w);
  space->setStateSamplerAllocator([&w, &c](const ob::StateSpace* s) {
    return std::make_shared<LaneSampler>(s, w, MixSeed(c.seed, 1), c.goal_bias);
  });
  auto cspace = std::make_shared<oc::RealVectorControlSpace>(space, 1);
  ob::RealVectorBounds cb(1);
  cb.setLow(-w.env.steer_step);
  cb.setHigh(w.env.steer_step);
  cspace->setBounds(cb);
  cspace->setControlSamplerAllocator([&w, &c](const oc::ControlSpace* s) {
    return std::make_shared<SteeringSampler>(s, w.env.steer_step, MixSeed(c.seed, 2));
  });
  auto si = std::make_shared<oc::SpaceInformation>(space, cspace);
  si->setStatePropagator(std::make_shared<Propagator>(si, w));
  si->setStateValidityChecker([&w](const ob::State* st) {
    const double* v = st->as<Vec>()->values;
    return std::abs(w.track->Project(v[kX], v[kY], HintOf(w, v[kS])).d) <= w.env.lane_half_width;
  });
  si->setPropagationStepSize(w.env.dt);
  si->setMinMaxControlDuration(1, static_cast<unsigned>(c.max_control_steps));
  si->setup();

  sim::LaneEnv env(w.track, w.env);
  const sim::EnvState& s0 = env.state();
  ob::ScopedState<ob::RealVectorStateSpace> start(space);
  start[kX] = s0.x; start[kY] = s0.y; start[kTheta] = s0.theta; start[kDelta] = s0.delta;
  start[kS] = s0.s;
  auto pdef = std::make_shared<ob::ProblemDefinition>(si);
  pdef->addStartState(start);
  auto goal = std::make_shared<ReachDistance>(si, w.distance);
  pdef->setGoal(goal);

  auto planner = std::make_shared<SeededSst>(si, static_cast<std::uint32_t>(MixSeed(c.seed, 3)));
  planner->setGoalBias(0.0);  // goal bias comes from the lane sampler
  planner->setSelectionRadius(c.selection_radius);
  planner->setPruningRadius(c.pruning_radius);
  planner->setProblemDefinition(pdef);
  planner->setNearestNeighbors<ompl::NearestNeighborsLinear>();  // runs setup(); needs pdef

  int calls = 0;
  const int cap = c.max_iterations;
  const auto t_start = std::chrono::steady_clock::now();
  const ob::PlannerTerminationCondition ptc = ob::plannerOrTerminationCondition(
      ob::plannerOrTerminationCondition(ob::timedPlannerTerminationCondition(c.time_limit_s),
                                        ob::PlannerTerminationCondition([goal] { return goal->reached(); })),
      ob::PlannerTerminationCondition([&calls, cap] { return ++calls > cap; }));
  const ob::PlannerStatus status = planner->solve(ptc);
  out.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t_start).count();
  out.iterations = calls;
  out.detail = status.asString();
  out.feasible = status == ob::PlannerStatus::EXACT_SOLUTION && pdef->hasExactSolution();
  if (out.feasible) {
    out.status = FeasibilityStatus::kFeasible;
  } else if (out.time_s >= c.time_limit_s) {
    out.status = FeasibilityStatus::kTimeout;
  } else if (calls > cap) {
    out.status = FeasibilityStatus::kIterationLimit;
  } else {
    out.status = FeasibilityStatus::kFailed;
  }
  oc::PlannerData data(si);
  planner->getPlannerData(data);
  out.tree_states = static_cast<int>(data.numVertices());
  if (auto sol = pdef->getSolutionPath()) {
    const auto& path = *sol->as<oc::PathControl>();
    for (std::size_t i = 0; i < path.getStateCount(); ++i) {
      const double* v = path.getState(i)->as<Vec>()->values;
      FeasiblePathPoint pt{v[kX], v[kY], v[kTheta], v[kDelta], v[kS], 0.0, 0};
      if (i < path.getControlCount()) {
        pt.ddelta = path.getControl(i)->as<Ctl>()->values[0];
        pt.steps = static_cast<int>(std::lround(path.getControlDuration(i) / w.env.dt));
      }
      out.reached_s = std::max(out.reached_s, v[kS]);
      out.path.push_back(pt);
    }
  }
  return out;
}

}  // namespace

Status FeasibilityConfig::Validate() const {
  auto bad = [](const char* f, const std::string& m) { return FieldError(std::string("feasible.") + f, m); };
  if (!(distance > 0 && distance <= 5000)) return bad("distance", "must be in (0, 5000] m");
  if (!(time_limit_s > 0 && time_limit_s <= 600)) return bad("time_limit_s", "must be in (0, 600] s");
  if (max_iterations < 1 || max_iterations > 10000000) return bad("max_iterations", "must be in [1, 1e7]");
  if (max_control_steps < 1 || max_control_steps > 50) return bad("max_control_steps", "must be in [1, 50]");
  if (!(goal_bias >= 0 && goal_bias <= 1)) return bad("goal_bias", "must be in [0, 1]");
  if (!(selection_radius > 0 && pruning_radius > 0)) return bad("selection_radius", "radii must be > 0");
  return {};
}

nlohmann::json ToJson(const FeasibilityConfig& c) {
  return {{"distance", c.distance},         {"time_limit_s", c.time_limit_s},
          {"max_iterations", c.max_iterations}, {"max_control_steps", c.max_control_steps},
          {"goal_bias", c.goal_bias},       {"seed", c.seed},
          {"selection_radius", c.selection_radius}, {"pruning_radius", c.pruning_radius}};
}

Result<FeasibilityConfig> FeasibilityConfigFromJson(const nlohmann::json& j,
                                                    const FeasibilityConfig& base) {
  FeasibilityConfig c = base;
  JsonReader r(j, "feasible");
  Status s = r.Number("distance", c.distance);
  if (s) s = r.Number("time_limit_s", c.time_limit_s);
  if (s) s = r.Integer("max_iterations", c.max_iterations);
  if (s) s = r.Integer("max_control_steps", c.max_control_steps);
  if (s) s = r.Number("goal_bias", c.goal_bias);
  if (s) s = r.Unsigned("seed", c.seed);
  if (s) s = r.Number("selection_radius", c.selection_radius);
  if (s) s = r.Number("pruning_radius", c.pruning_radius);
  if (s) s = r.RejectUnknown();
  RA_TRY(s);
  RA_TRY(c.Validate());
  return c;
}

std::string_view FeasibilityStatusName(FeasibilityStatus status) {
  switch (status) {
    case FeasibilityStatus::kFeasible: return "feasible";
    case FeasibilityStatus::kTimeout: return "timeout";
    case FeasibilityStatus::kIterationLimit: return "iteration_limit";
    case FeasibilityStatus::kFailed: return "failed";
  }
  return "failed";
}

Result<FeasibilityResult> CheckFeasibility(std::shared_ptr<const sim::Track> track,
                                           const sim::EnvConfig& env, const FeasibilityConfig& config) {
  if (track == nullptr || track->size() < 2) {
    return MakeError(ErrorKind::kInvalidArgument, "invalid_track", "the feasibility check needs a track");
  }
  RA_TRY(config.Validate());
  RA_TRY(env.Validate());
  InitOmplOnce();
  const double end = std::min(config.distance + 10.0, track->length() - env.lookahead);
  const World world{track, env, {env.speed, env.lf, env.lr, env.dt}, config.distance, end};
  if (config.distance > end) {
    return FieldError("feasible.distance", "the track is shorter than the distance");
  }
  FeasibilityResult out;
  try {
    return Plan(world, config);
  } catch (const std::exception& e) {
    out.detail = e.what();
  } catch (...) {
    out.detail = "unknown exception";
  }
  return out;
}

nlohmann::json ToJson(const FeasibilityResult& r, bool path) {
  nlohmann::json j = {{"feasible", r.feasible},       {"status", FeasibilityStatusName(r.status)},
                      {"detail", r.detail},
                      {"time_s", r.time_s},           {"reached_s", r.reached_s},
                      {"tree_states", r.tree_states}, {"iterations", r.iterations}};
  if (path) {
    nlohmann::json rows = nlohmann::json::array();
    for (const FeasiblePathPoint& p : r.path) {
      rows.push_back({{"x", p.x}, {"y", p.y}, {"theta", p.theta}, {"delta", p.delta},
                      {"s", p.s}, {"ddelta", p.ddelta}, {"steps", p.steps}});
    }
    j["path"] = std::move(rows);
  }
  return j;
}

}  // namespace ra::baselines
