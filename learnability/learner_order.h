// The predicted learner order (docs/learnability.md, "The combined rule"): candidates
// ordered by what a learner is predicted to reach. Chosen on the reward suite's design
// half (experiments/reward_suite/design/results.md) among the candidates listed in
// docs/learnability.md, before anything ran on the validation half.
//
// Rule, lexicographic:
//   1. achievable first: achievability ≥ kAchievableShare (a reward under which even a
//      perfect-model search quits within the first tenth of the episode trains agents
//      that quit too: the negative-living case);
//   2. smaller planner |d| first (how closely the planner's path holds the centre line
//      under the reward: the agents' tracking followed it at every level of the design
//      half, where the planner's steps did not);
//   3. the planner's own order (steps, then |d|) last.
// The learnability measures (effective horizon, k = 1 greedy fraction, action gap) are
// not in it: every combination with them ordered the design half worse (same page).
#pragma once

#include <string>
#include <vector>

namespace ra::learnability {

inline constexpr double kAchievableShare = 0.1;

struct LearnerRow {
  std::string name;
  // Normalised achievement in [0, 1]: the ladder area when there is a ladder, else mean
  // steps / max_steps.
  double achievability = 0;
  double planner_abs_d = 0;    // the planner's mean |d|, m (mean over the levels with a ladder)
  int planner_rank = 0;        // 1 = the planner's best (its steps, then |d|)
};

// Names in predicted order, best first; the order of equal rows is the planner's.
std::vector<std::string> PredictedLearnerOrder(std::vector<LearnerRow> rows);

// One sentence naming the rule, for reports.
std::string LearnerOrderRule();

}  // namespace ra::learnability
