// Simulator throughput (docs/environment.md bar: ≥ 5 M steps/s per core with the observation).
#include <benchmark/benchmark.h>

#include <vector>

#include "common/rng.h"
#include "sim/lane_env.h"

namespace {

// Random-but-bounded steering keeps the car near the lane; episodes restart on done.
template <bool kWithObservation>
void BM_SimStep(benchmark::State& state) {
  ra::sim::EnvConfig config;
  config.max_steps = 100000;
  config.lane_half_width = 1e6;  // never leave: measure stepping, not resets
  ra::sim::LaneEnv env = ra::sim::LaneEnv::ForSeed(1, config);
  ra::Rng rng(3);
  std::uint32_t actions = 0;
  double sink = 0;
  for (auto _ : state) {
    if ((actions & 31u) == 0) actions = static_cast<std::uint32_t>(rng.NextU64()) | 1u;
    const int a = env.state().delta > 0.05 ? 2 : env.state().delta < -0.05 ? 0 : static_cast<int>(actions % 3);
    actions >>= 1;
    if constexpr (kWithObservation) {
      const ra::sim::StepResult r = env.Step(a);
      sink += r.obs[9];
    } else {
      sink += env.Advance(a).reward;
    }
    if (env.done()) env.Reset();
  }
  benchmark::DoNotOptimize(sink);
  state.SetItemsProcessed(state.iterations());
  state.counters["steps_per_s"] = benchmark::Counter(static_cast<double>(state.iterations()),
                                                      benchmark::Counter::kIsRate);
}

void BM_SimStepWithObservation(benchmark::State& s) { BM_SimStep<true>(s); }
void BM_SimStepWithoutObservation(benchmark::State& s) { BM_SimStep<false>(s); }

BENCHMARK(BM_SimStepWithObservation);
BENCHMARK(BM_SimStepWithoutObservation);

// Planner steps (Transit, the reward's inputs without lookahead) of `lanes` independent
// cars stepped in turn, as lockstep rollouts would: how much of a step is latency that
// another car's step can fill (docs/mcts.md, "Lockstep rollouts").
void BM_TransitLanes(benchmark::State& state) {
  const auto lanes = static_cast<std::size_t>(state.range(0));
  ra::sim::EnvConfig config;
  std::vector<ra::sim::LaneEnv> envs;
  for (std::size_t i = 0; i < lanes; ++i) envs.push_back(ra::sim::LaneEnv::ForSeed(1 + i, config));
  std::vector<ra::reward::StepVars> vars(lanes);
  ra::Rng rng(3);
  std::int64_t steps = 0;
  for (auto _ : state) {
    for (std::size_t i = 0; i < lanes; ++i) {
      ra::sim::LaneEnv& env = envs[i];
      // Steer toward the centre, with a random action one step in four: in the lane.
      const double d = env.state().d, psi = env.state().psi;
      const int a = (rng.NextU64() & 3u) == 0 ? static_cast<int>(rng.Below(3)) : (d + 2 * psi > 0 ? 2 : 0);
      env.Transit(a, &vars[i]);
      if (env.done()) env.Reset();
    }
    steps += static_cast<std::int64_t>(lanes);
  }
  benchmark::DoNotOptimize(vars.data());
  state.counters["steps_per_s"] = benchmark::Counter(static_cast<double>(steps), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_TransitLanes)->Arg(1)->Arg(2)->Arg(4)->Arg(8)->ArgNames({"lanes"});

}  // namespace

BENCHMARK_MAIN();
