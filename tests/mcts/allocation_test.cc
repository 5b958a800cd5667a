// The search's inner loops allocate nothing: once the first decision has sized the tree
// and the rollout buffers, later decisions (select, expand, rollout, reward batch,
// backup) make no heap allocation, for every rollout policy. Counted by replacing the
// global operator new in this test binary.
#include <atomic>
#include <cstdlib>
#include <memory>
#include <new>

#include <gtest/gtest.h>

#include "mcts/uct_planner.h"
#include "reward/compiled_reward.h"

namespace {
std::atomic<long> g_allocations{0};
}  // namespace

// AddressSanitizer brings its own operator new in every form; replacing some of them here
// would pair its allocations with our free (alloc-dealloc-mismatch). The count is a
// property of the Release code, so the sanitizer tree skips it.
#ifndef __SANITIZE_ADDRESS__
void* operator new(std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
#endif

namespace ra::mcts {
namespace {

TEST(UctPlanner, DecisionsAfterTheFirstAllocateNothing) {
#ifdef __SANITIZE_ADDRESS__
  GTEST_SKIP() << "allocations are counted by replacing operator new, which AddressSanitizer owns";
#endif
  auto compiled = reward::Compile("off_track ? -10 : (vx * cos(psi) - abs(d) + 0.1 * look2) * 0.1");
  ASSERT_TRUE(compiled) << compiled.error().message;
  const auto reward = std::make_shared<const reward::CompiledReward>(std::move(*compiled));
  for (RolloutPolicy rollout :
       {RolloutPolicy::kRandom, RolloutPolicy::kHold, RolloutPolicy::kPurePursuit, RolloutPolicy::kGreedy}) {
    sim::LaneEnv env = sim::LaneEnv::ForSeed(3, sim::EnvConfig{}, reward);
    MctsConfig config;
    config.rollout = rollout;
    UctPlanner planner(config);
    planner.BeginEpisode(env, 11);
    env.Advance(planner.Decide(env));  // sizes the tree and the buffers
    const long before = g_allocations.load();
    for (int k = 0; k < 20 && !env.done(); ++k) env.Advance(planner.Decide(env));
    EXPECT_EQ(g_allocations.load() - before, 0) << "rollout policy " << static_cast<int>(rollout);
    EXPECT_GT(planner.sim_steps(), 0);
  }
}

}  // namespace
}  // namespace ra::mcts
