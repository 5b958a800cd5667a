// MCTS throughput: iterations and simulator steps per second during search, clone per
// node against replay from the root, on one core and on all (the ranking's episodes), and
// the CPU seconds of one whole SPEC-default ranking episode.
#include <memory>

#include <benchmark/benchmark.h>

#include "mcts/rank.h"
#include "mcts/uct_planner.h"
#include "reward/compiled_reward.h"

namespace {

std::shared_ptr<const ra::reward::CompiledReward> PaperR3() {
  auto r = ra::reward::Compile(
      "param lambda = 1.0 in [0, 5]; param eta = 0.1 in [0.01, 1]; param p0 = -10 in [-200, 0];"
      "off_track ? p0 : (vx * cos(psi) - lambda * abs(d)) * eta");
  return std::make_shared<const ra::reward::CompiledReward>(std::move(*r));
}

// One decision = the SPEC default of 200 iterations from a fresh tree.
void BM_Decision(benchmark::State& state) {
  const auto mode = static_cast<ra::mcts::StateMode>(state.range(0));
  ra::sim::LaneEnv env = ra::sim::LaneEnv::ForSeed(1, ra::sim::EnvConfig{}, PaperR3());
  ra::mcts::MctsConfig config;
  std::int64_t iterations = 0, steps = 0;
  for (auto _ : state) {
    ra::mcts::UctPlanner planner(config, mode);
    planner.BeginEpisode(env, 1);
    planner.Search(env);
    iterations += config.iterations;
    steps += planner.sim_steps();
  }
  state.counters["iterations_per_s"] = benchmark::Counter(static_cast<double>(iterations), benchmark::Counter::kIsRate);
  state.counters["sim_steps_per_s"] = benchmark::Counter(static_cast<double>(steps), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_Decision)->Arg(0)->Arg(1)->ArgNames({"replay"})->Unit(benchmark::kMillisecond);

// Whole short episodes through the ranking on 1 thread and on all cores.
void BM_RankEpisodes(benchmark::State& state) {
  ra::mcts::RankConfig config;
  config.env.max_steps = 200;
  config.tracks = 4;
  config.references = false;
  config.threads = static_cast<int>(state.range(0));
  std::vector<ra::mcts::Candidate> candidates = {{"r3", PaperR3()}};
  std::int64_t steps = 0, decisions = 0;
  for (auto _ : state) {
    auto report = ra::mcts::Rank(candidates, config);
    steps += report->sim_steps;
    decisions += report->ranking[0].stats.episodes * 200;
  }
  state.counters["sim_steps_per_s"] = benchmark::Counter(static_cast<double>(steps), benchmark::Counter::kIsRate);
  state.counters["iterations_per_s"] = benchmark::Counter(static_cast<double>(decisions * config.mcts.iterations), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_RankEpisodes)->Arg(1)->Arg(2)->ArgNames({"threads"})->Unit(benchmark::kMillisecond)->UseRealTime();

// The real workload: one whole ranking episode of paper_r3 at the SPEC defaults (1000
// decisions of K = 200, H = 30, fresh tree each decision) on one thread, as `rank` runs
// it. CPU seconds per episode is the figure the ranking's cost is quoted in; with
// reuse=1 the kept subtree is measured too.
void BM_RankingEpisode(benchmark::State& state) {
  ra::mcts::RankConfig config;
  config.tracks = 1;
  config.threads = 1;
  config.references = false;
  config.mcts.reuse = state.range(0) != 0;
  std::vector<ra::mcts::Candidate> candidates = {{"paper_r3", PaperR3()}};
  std::int64_t steps = 0, iterations = 0, episodes = 0;
  double cpu = 0;
  std::uint64_t seed = 0;
  for (auto _ : state) {
    config.seed0 = seed++ % 8;  // a few tracks, so one easy track does not decide the figure
    auto report = ra::mcts::Rank(candidates, config);
    steps += report->sim_steps;
    cpu += report->candidate_cpu_s;
    iterations += static_cast<std::int64_t>(report->ranking[0].stats.mean_steps) * config.mcts.iterations;
    ++episodes;
  }
  state.counters["cpu_s_per_episode"] = cpu / static_cast<double>(episodes);
  state.counters["iterations_per_s"] = benchmark::Counter(static_cast<double>(iterations), benchmark::Counter::kIsRate);
  state.counters["sim_steps_per_episode"] = static_cast<double>(steps) / static_cast<double>(episodes);
}
BENCHMARK(BM_RankingEpisode)->Arg(0)->Arg(1)->ArgNames({"reuse"})->Unit(benchmark::kMillisecond)->Iterations(8);

}  // namespace

BENCHMARK_MAIN();
