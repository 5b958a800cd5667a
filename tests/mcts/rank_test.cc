#include "mcts/rank.h"

#include <chrono>
#include <cstdlib>
#include <thread>
#include <memory>

#include <gtest/gtest.h>

#include "reward/compiled_reward.h"

namespace ra::mcts {
namespace {

std::shared_ptr<const reward::CompiledReward> Reward(const char* source) {
  auto r = reward::Compile(source);
  EXPECT_TRUE(r) << source << ": " << r.error().message;
  return std::make_shared<const reward::CompiledReward>(std::move(*r));
}

// Small worlds keep the suite fast: short episodes, a modest search budget.
RankConfig SmallConfig(int tracks) {
  RankConfig c;
  c.env.max_steps = 150;
  c.mcts.iterations = 40;
  c.tracks = tracks;
  c.threads = 2;
  return c;
}

// A never-steering reference, built here: mcts does not depend on baselines.
class Hold : public sim::Policy {
 public:
  int Act(const sim::LaneEnv&) override { return sim::kHoldAction; }
};

std::vector<sim::NamedPolicy> StandardRefs() {
  return {{"hold", [] { return std::make_unique<Hold>(); }}};
}

std::vector<Candidate> ObviousCandidates() {
  return {{"leaving_pays", Reward("off_track ? 100 : 0")},
          {"survival", Reward("off_track ? 0 : 1")},
          {"centering", Reward("off_track ? -100 : 1 - abs(d)")}};
}

TEST(Rank, ConstructedCandidatesRankInTheirObviousOrder) {
  auto report = Rank(ObviousCandidates(), SmallConfig(20), {}, StandardRefs());
  ASSERT_TRUE(report) << report.error().message;
  ASSERT_EQ(report->ranking.size(), 3u);
  EXPECT_EQ(report->ranking[0].stats.name, "centering");
  EXPECT_EQ(report->ranking[1].stats.name, "survival");
  EXPECT_EQ(report->ranking[2].stats.name, "leaving_pays");
  EXPECT_EQ(report->ranking[0].rank, 1);
  ASSERT_EQ(report->references.size(), 1u);
  EXPECT_EQ(report->references[0].name, "hold");
  EXPECT_EQ(report->references[0].episodes, 20);
  // Paying for leaving makes the planner leave sooner than not steering at all.
  EXPECT_LT(report->ranking[2].stats.mean_steps, report->references[0].mean_steps);
  EXPECT_TRUE(report->ranking[1].separated_from_next);
  EXPECT_EQ(report->ranking[0].stats.episodes, 20);
  EXPECT_GT(report->ranking[0].stats.sim_steps, 20 * 150);  // planning steps are counted
}

nlohmann::json WithoutWallTimes(nlohmann::json j) {
  j.erase("wall_s");
  j.erase("candidate_cpu_s");
  for (auto& row : j["ranking"]) row.erase("wall_s");
  for (auto& row : j["references"]) row.erase("wall_s");
  return j;
}

TEST(Rank, IdenticalResultsForOneAndTwoThreads) {
  RankConfig one = SmallConfig(6), two = SmallConfig(6);
  one.threads = 1;
  two.threads = 2;
  auto a = Rank(ObviousCandidates(), one), b = Rank(ObviousCandidates(), two);
  ASSERT_TRUE(a && b);
  EXPECT_EQ(WithoutWallTimes(ToJson(*a, true)).dump(), WithoutWallTimes(ToJson(*b, true)).dump());
}

TEST(Rank, PairedTestSeparatesTheObviousPairButNotTwins) {
  RankConfig c = SmallConfig(10);
  c.references = false;
  auto twins = Rank({{"a", Reward("off_track ? 0 : 1")}, {"b", Reward("off_track ? 0 : 1")}}, c);
  ASSERT_TRUE(twins);
  EXPECT_FALSE(twins->ranking[0].separated_from_next);
  EXPECT_FALSE(twins->ranking[0].abs_d_separated_from_next);
  EXPECT_EQ(twins->ranking[0].stats.steps, twins->ranking[1].stats.steps);
  auto pair = Rank({{"good", Reward("off_track ? -100 : 1 - abs(d)")},
                    {"bad", Reward("off_track ? 100 : 0")}}, c);
  ASSERT_TRUE(pair);
  EXPECT_EQ(pair->ranking[0].stats.name, "good");
  EXPECT_TRUE(pair->ranking[0].separated_from_next);
}

TEST(Rank, AdaptiveModeSpendsFewerEpisodesForTheSameOrder) {
  RankConfig fixed = SmallConfig(40);
  fixed.references = false;
  RankConfig adaptive = fixed;
  adaptive.adaptive = true;
  auto f = Rank(ObviousCandidates(), fixed), a = Rank(ObviousCandidates(), adaptive);
  ASSERT_TRUE(f && a);
  EXPECT_EQ(a->adaptive.episodes_planned, 120);
  EXPECT_LT(a->adaptive.episodes_run, f->adaptive.episodes_run);
  ASSERT_EQ(a->ranking.size(), f->ranking.size());
  for (std::size_t i = 0; i < f->ranking.size(); ++i) {
    EXPECT_EQ(a->ranking[i].stats.name, f->ranking[i].stats.name);
  }
  EXPECT_TRUE(a->ranking[2].settled_early);  // leaving_pays is certain early
}

// Two candidates that both keep the lane on every track tie on steps; adaptive mode then
// settles their order on the tie-break, mean |d|, once its paired interval excludes 0, and
// verify mode finishes the skipped episodes to show the fixed-N order is the same.
TEST(Rank, AdaptiveSettlesSurvivorsOnTheTieBreakAndVerifiesTheOrder) {
  RankConfig c = SmallConfig(40);
  c.references = false;
  c.adaptive = true;
  c.adaptive_verify = true;
  const std::vector<Candidate> survivors = {{"survival", Reward("off_track ? 0 : 1")},
                                            {"centering", Reward("off_track ? -100 : 1 - abs(d)")}};
  auto a = Rank(survivors, c);
  ASSERT_TRUE(a) << a.error().message;
  ASSERT_EQ(a->ranking.size(), 2u);
  EXPECT_EQ(a->ranking[0].stats.name, "centering");
  EXPECT_EQ(a->ranking[0].stats.mean_steps, 150.0);
  EXPECT_EQ(a->ranking[1].stats.mean_steps, 150.0);
  EXPECT_FALSE(a->ranking[0].separated_from_next);  // on steps they are not separated
  EXPECT_TRUE(a->ranking[0].abs_d_separated_from_next);  // on the tie-break they are
  EXPECT_TRUE(a->ranking[0].settled_early);
  EXPECT_TRUE(a->ranking[1].settled_early);
  EXPECT_LT(a->adaptive.episodes_run, 80);
  EXPECT_TRUE(a->adaptive.verified);
  EXPECT_TRUE(a->adaptive.order_equals_fixed);
  EXPECT_EQ(a->adaptive.fixed_order, (std::vector<std::string>{"centering", "survival"}));
  EXPECT_LT(a->adaptive.sim_steps_run, a->adaptive.sim_steps_fixed);
  const nlohmann::json j = ToJson(*a);
  EXPECT_EQ(j["adaptive"]["verify"]["order_equals_fixed"], true);
  EXPECT_EQ(j["adaptive"]["sim_steps_run"], a->adaptive.sim_steps_run);

  // Twins tie on steps and on |d| on every seed: never settled, every episode is run.
  c.adaptive_verify = false;
  auto twins = Rank({{"a", Reward("off_track ? 0 : 1")}, {"b", Reward("off_track ? 0 : 1")}}, c);
  ASSERT_TRUE(twins);
  EXPECT_EQ(twins->adaptive.episodes_run, 80);
  EXPECT_FALSE(ToJson(*twins)["adaptive"].contains("verify"));

  RankConfig bad = SmallConfig(3);
  bad.adaptive_verify = true;
  auto r = Rank(survivors, bad);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().field, "adaptive_verify");
}

TEST(Rank, BadInputsAreClearErrors) {
  RankConfig zero = SmallConfig(0);
  auto r = Rank(ObviousCandidates(), zero);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().field, "tracks.count");
  RankConfig iters = SmallConfig(3);
  iters.mcts.iterations = 0;
  r = Rank(ObviousCandidates(), iters);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().field, "mcts.iterations");
  iters.mcts.iterations = kMaxIterations + 1;
  EXPECT_FALSE(Rank(ObviousCandidates(), iters));
  RankConfig c = SmallConfig(3);
  c.mcts.c = std::numeric_limits<double>::infinity();
  r = Rank(ObviousCandidates(), c);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().field, "mcts.c");
  EXPECT_FALSE(Rank({}, SmallConfig(3)));
  auto dup = Rank({{"x", Reward("1")}, {"x", Reward("2")}}, SmallConfig(3));
  ASSERT_FALSE(dup);
  EXPECT_EQ(dup.error().code, "duplicate_candidate");
}

TEST(Rank, CancellationStopsTheRanking) {
  std::atomic<bool> cancel{true};
  RunControl control;
  control.cancel = &cancel;
  auto r = Rank(ObviousCandidates(), SmallConfig(5), control);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().kind, ErrorKind::kCancelled);
}

// A budget that would take minutes (100 000 iterations per decision, 1000 decisions per
// episode): the planner polls the flag inside the search, so cancelling mid-decision
// ends the ranking within 0.5 s.
TEST(Rank, CancelMidSearchEndsWithinHalfASecond) {
  RankConfig c = SmallConfig(4);
  c.env.max_steps = 1000;
  c.mcts.iterations = kMaxIterations;
  c.mcts.decision_budget = DecisionBudget::kFixed;  // adaptive decisions end in milliseconds
  c.references = false;
  std::atomic<bool> cancel{false};
  RunControl control;
  control.cancel = &cancel;
  using Clock = std::chrono::steady_clock;
  Clock::time_point requested;
  std::thread canceller([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    requested = Clock::now();
    cancel = true;
  });
  auto r = Rank(ObviousCandidates(), c, control);
  const double after = std::chrono::duration<double>(Clock::now() - requested).count();
  canceller.join();
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().kind, ErrorKind::kCancelled);
  EXPECT_LT(after, 0.5);
}

// A reward that is not finite is a per-candidate error: the episode stops, the row says
// why and where, the other candidates are still ranked, for any thread count.
TEST(Rank, NonFiniteRewardsFailTheirCandidateOnlyAndSayWhere) {
  std::vector<Candidate> candidates = {{"minus_inf", Reward("0 - 1/0")},
                                       {"survival", Reward("off_track ? 0 : 1")},
                                       {"nan", Reward("0/0")},
                                       {"nan_off_center", Reward("abs(d) > 0.6 ? 0/0 : 1 - abs(d)")},
                                       {"centering", Reward("off_track ? -100 : 1 - abs(d)")}};
  RankConfig c = SmallConfig(4);
  c.threads = 1;
  auto one = Rank(candidates, c);
  c.threads = 2;
  auto two = Rank(candidates, c);
  ASSERT_TRUE(one) << one.error().message;
  ASSERT_TRUE(two) << two.error().message;
  ASSERT_EQ(one->ranking.size(), 2u);
  EXPECT_EQ(one->ranking[0].stats.name, "centering");
  EXPECT_EQ(one->ranking[1].stats.name, "survival");
  ASSERT_EQ(one->failed.size(), 3u);
  EXPECT_EQ(one->failed[0].name, "minus_inf");
  EXPECT_EQ(one->failed[0].error.what, "reward is -inf");
  EXPECT_EQ(one->failed[0].track_seed, 0u);
  EXPECT_EQ(one->failed[1].name, "nan");
  EXPECT_EQ(one->failed[1].error.what, "reward is nan");
  EXPECT_EQ(one->failed[2].name, "nan_off_center");
  EXPECT_EQ(one->failed[2].error.what, "reward is nan");
  EXPECT_GT(std::abs(one->failed[2].error.vars[reward::Var::kD]), 0.6);  // where it is nan
  const nlohmann::json j = ToJson(*one);
  ASSERT_EQ(j["failed"].size(), 3u);
  EXPECT_EQ(j["failed"][0]["error"]["code"], "non_finite_reward");
  EXPECT_EQ(j["failed"][0]["error"]["reward"], "-inf");
  EXPECT_EQ(j["failed"][1]["error"]["reward"], "nan");
  EXPECT_TRUE(j["failed"][2]["error"]["vars"].contains("psi"));
  EXPECT_EQ(WithoutWallTimes(j).dump(), WithoutWallTimes(ToJson(*two)).dump());
}

TEST(RankConfig, JsonRoundTripAndStrictKeys) {
  RankConfig c = SmallConfig(12);
  c.seed0 = 500;
  c.adaptive = true;
  auto back = RankConfigFromJson(ToJson(c));
  ASSERT_TRUE(back) << back.error().message;
  EXPECT_EQ(ToJson(*back), ToJson(c));
  auto bad = RankConfigFromJson({{"trakcs", {{"count", 3}}}});
  ASSERT_FALSE(bad);
  EXPECT_EQ(bad.error().field, "trakcs");
  auto nested = RankConfigFromJson({{"tracks", {{"count", 3}, {"sed", 1}}}});
  ASSERT_FALSE(nested);
  EXPECT_EQ(nested.error().field, "tracks.sed");
  auto cap = RankConfigFromJson({{"tracks", {{"count", kMaxTracks + 1}}}});
  ASSERT_FALSE(cap);
  EXPECT_EQ(cap.error().field, "tracks.count");
}

}  // namespace
}  // namespace ra::mcts
