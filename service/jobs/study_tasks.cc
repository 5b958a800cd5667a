#include "service/jobs/study_tasks.h"

#include <algorithm>
#include <memory>
#include <mutex>

#include "service/jobs/reward_check.h"

namespace ra::service {

experiments::ProgressFor JobProgress(const RunControl& control, std::vector<double> weights) {
  struct State {
    std::mutex mu;
    std::vector<double> weights;
    std::size_t next = 0;
  };
  auto state = std::make_shared<State>();
  state->weights = std::move(weights);
  double total = 0;
  for (double x : state->weights) total += x;
  return [state, total, &control](const std::string&) -> std::function<void(double)> {
    std::lock_guard lock(state->mu);
    const std::size_t phase = std::min(state->next++, state->weights.size() - 1);
    double before = 0;
    for (std::size_t i = 0; i < phase; ++i) before += state->weights[i];
    const double w = state->weights[phase];
    return [&control, before, w, total](double f) { control.Progress(total > 0 ? (before + f * w) / total : 0); };
  };
}

experiments::TrainingExecutor TrainingTaskExecutor(TaskRunner& tasks, const std::vector<std::string>& names) {
  return [&tasks, names](const std::vector<experiments::TrainingUnit>& units, const std::function<void(int)>& done)
             -> Result<std::vector<experiments::TrainedAgent>> {
    std::vector<nlohmann::json> specs;
    for (const auto& u : units) {
      nlohmann::json spec = experiments::ToJson(u, names[static_cast<std::size_t>(u.reward)]);
      spec["task"] = "training";
      specs.push_back(std::move(spec));
    }
    int reported = 0;
    RA_ASSIGN_OR_RETURN(auto results, tasks.RunTasks(specs, [&](int finished) {
      if (finished > reported) done(finished - reported);
      reported = std::max(reported, finished);
    }));
    std::vector<experiments::TrainedAgent> out;
    for (const auto& r : results) {
      RA_ASSIGN_OR_RETURN(auto agent, experiments::TrainedAgentFromJson(r));
      out.push_back(std::move(agent));
    }
    return out;
  };
}

Result<nlohmann::json> RunTrainingTask(const JobContext& ctx, const nlohmann::json& spec) {
  RA_ASSIGN_OR_RETURN(auto named, experiments::TrainingUnitFromJson(spec));
  RA_ASSIGN_OR_RETURN(auto compiled, CompileNamedEntry(ctx.config, named.reward_name));
  const experiments::StudyReward reward{named.reward_name, named.reward_name, compiled};
  RA_ASSIGN_OR_RETURN(auto agent, experiments::RunTrainingUnit(reward, named.unit, ctx.control));
  return experiments::ToJson(agent);
}

}  // namespace ra::service
