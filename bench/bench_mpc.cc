// Reference-solver figures (docs/references.md): full-episode MPC solve time (1000
// steps), receding-horizon solve time and iterations per step (H = 40), and the OMPL
// planner's time to its first solution. Run: build/bench/bench_mpc
#include <memory>

#include <benchmark/benchmark.h>

#include "baselines/mpc.h"
#include "baselines/ompl_feasibility.h"
#include "sim/track.h"

namespace {

using namespace ra;

baselines::MpcProblem Problem(std::uint64_t seed, const sim::EnvConfig& env) {
  return {std::make_shared<const sim::Track>(sim::Track::Generate(seed, env)), env, nullptr, {}};
}

void BM_MpcFullEpisode(benchmark::State& state) {
  const sim::EnvConfig env;  // 1000 steps
  const baselines::MpcConfig config;
  const auto problem = Problem(static_cast<std::uint64_t>(state.range(0)), env);
  baselines::MpcResult last;
  for (auto _ : state) {
    auto r = baselines::SolveMpc(problem, config);
    last = *r;
  }
  state.counters["iterations"] = last.iterations;
  state.counters["solve_s"] = last.solve_s;
  state.counters["anchor_rounds"] = last.anchor_rounds;
  state.counters["optimal"] = last.status == solvers::SolveStatus::kOptimal;
  state.counters["steps_in_lane"] = last.steps_in_lane;
}
BENCHMARK(BM_MpcFullEpisode)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->Iterations(3);

void BM_MpcRecedingPerStep(benchmark::State& state) {
  sim::EnvConfig env;
  env.max_steps = 200;
  baselines::MpcConfig config;
  config.mode = baselines::MpcMode::kReceding;
  config.horizon = 40;
  config.quantize = state.range(0) != 0;
  const auto problem = Problem(1, env);
  baselines::MpcResult last;
  for (auto _ : state) {
    auto r = baselines::SolveMpc(problem, config);
    last = *r;
  }
  state.counters["step_ms"] = 1e3 * last.solve_s / last.solves;
  state.counters["max_step_ms"] = 1e3 * last.max_step_solve_s;
  state.counters["iter_per_step"] = static_cast<double>(last.iterations) / last.solves;
  state.counters["steps_in_lane"] = last.steps_in_lane;
}
BENCHMARK(BM_MpcRecedingPerStep)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->Iterations(2);

void BM_OmplFirstSolution(benchmark::State& state) {
  const sim::EnvConfig env;
  auto track = std::make_shared<const sim::Track>(sim::Track::Generate(1, env));
  baselines::FeasibilityConfig config;
  config.distance = static_cast<double>(state.range(0));
  baselines::FeasibilityResult last;
  for (auto _ : state) last = baselines::CheckFeasibility(track, env, config).value();
  state.counters["found"] = last.feasible;
  state.counters["first_solution_s"] = last.time_s;
  state.counters["tree_states"] = last.tree_states;
}
BENCHMARK(BM_OmplFirstSolution)->Arg(50)->Arg(100)->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace

BENCHMARK_MAIN();
