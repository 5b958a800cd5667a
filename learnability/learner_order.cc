#include "learnability/learner_order.h"

#include <algorithm>
#include <tuple>

namespace ra::learnability {

std::vector<std::string> PredictedLearnerOrder(std::vector<LearnerRow> rows) {
  auto key = [](const LearnerRow& r) {
    return std::make_tuple(r.achievability >= kAchievableShare ? 0 : 1, r.planner_abs_d, r.planner_rank);
  };
  std::stable_sort(rows.begin(), rows.end(),
                   [&](const LearnerRow& a, const LearnerRow& b) { return key(a) < key(b); });
  std::vector<std::string> names;
  for (const LearnerRow& r : rows) names.push_back(r.name);
  return names;
}

std::string LearnerOrderRule() {
  return "chosen on the suite's design half: achievable first (planner share >= 0.1 of max steps, or ladder "
         "area), then smaller planner |d|, then the planner's order";
}

}  // namespace ra::learnability
