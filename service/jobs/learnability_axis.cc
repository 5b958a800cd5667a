#include "service/jobs/learnability_axis.h"

#include <cstdint>

namespace ra::service {

Result<bool> ReadLearnabilityFlag(const nlohmann::json& request) {
  if (!request.contains("learnability")) return false;
  if (!request.at("learnability").is_boolean()) {
    return FieldError("learnability", "must be a boolean (true: the learnability axis in the result)");
  }
  return request.at("learnability").get<bool>();
}

Result<nlohmann::json> LearnabilityAxis(const mcts::RankReport& report,
                                        const std::vector<learnability::LearnabilityCandidate>& candidates,
                                        const std::atomic<bool>* cancel) {
  nlohmann::json j = mcts::ToJson(report, false);
  RA_TRY(learnability::AttachLearnability(j, report, candidates, {}, cancel));
  std::int64_t sim_steps = 0;
  for (const auto& row : j.at("ranking")) {
    if (row.contains("learnability")) sim_steps += row.at("learnability").at("sim_steps").get<std::int64_t>();
  }
  return nlohmann::json{{"ranking", j.at("ranking")},
                        {"predicted_learner_order", j.at("predicted_learner_order")},
                        {"learner_order_rule", j.at("learner_order_rule")},
                        {"learnability_config", j.at("learnability_config")},
                        {"sim_steps", sim_steps}};
}

}  // namespace ra::service
