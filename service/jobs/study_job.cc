// `study` jobs over the job's rewards: by default the ranking-agreement study across
// difficulty ladders (experiments/ranking_agreement/ladder_study.h) — MCTS speed and
// budget ladders against DQN agents trained at every level; with "study": {"kind":
// "predictive-validity", …} the predictive-validity study
// (experiments/predictive_validity/predictive_study.h) — how well the planner, the
// learnability axis, the combined rule and a training probe predict trained agents. On
// workers sharing a store both run their planner episodes (as in rank jobs) and every
// agent's training and evaluation as tasks, so one study spreads over every worker on
// every host. The result is the study's results.json, the same apart from the `*_cpu_s`
// fields whoever ran which task; results.md and the SVG plots are artifacts. With
// "learnability": true the ladder study's results also carry the learnability axis.

#include <algorithm>
#include <memory>
#include <variant>

#include <fmt/format.h>

#include "experiments/predictive_validity/predictive_study.h"
#include "experiments/ranking_agreement/ladder_plots.h"
#include "experiments/ranking_agreement/ladder_study.h"
#include "experiments/ranking_agreement/training_tasks.h"
#include "learnability/learnability_config.h"
#include "service/jobs/episode_task_executor.h"
#include "service/jobs/job_kind.h"
#include "service/jobs/job_work.h"
#include "service/jobs/learnability_axis.h"
#include "service/jobs/reward_check.h"
#include "service/jobs/study_tasks.h"
#include "service/jobs/work_caps.h"

namespace ra::service {
namespace {

using experiments::LadderStudyArgs;
using experiments::PredictiveArgs;

constexpr std::string_view kPredictive = "predictive-validity";

// One DQN training step costs about this many MCTS simulator steps of CPU time (the
// committed study, experiments/ranking_agreement/ladder: 7.3 M simulator steps per CPU-s
// in the MCTS ladders, 10.8 k training steps per CPU-s): weighs the phases' progress.
constexpr double kSimStepsPerTrainStep = 680;

// The study's phases in the order it runs them (per rollout policy the speed ladder and
// the budget ladder, then every training at once), weighed by their estimated work.
std::vector<double> PhaseWeights(const LadderStudyArgs& a, int rewards,
                                 const std::vector<experiments::StudyDqnLevel>& levels) {
  std::vector<double> w;
  for (mcts::RolloutPolicy r : a.rollouts) {
    w.push_back(LadderSimSteps(experiments::StudyRankConfig(a, r, false), rewards));
    w.push_back(LadderSimSteps(experiments::StudyRankConfig(a, r, true), rewards));
  }
  double train_steps = 0;
  for (const auto& level : levels) train_steps += static_cast<double>(level.config.steps);
  w.push_back(train_steps * rewards * a.train_seeds * kSimStepsPerTrainStep);
  return w;
}

// A parse error of the study's config, its field named "study.<field>".
Error InStudy(Error e) {
  const std::string field = e.field.empty() ? "study" : "study." + e.field;
  if (!e.field.empty() && e.message.starts_with(e.field + ": ")) e.message = e.message.substr(e.field.size() + 2);
  e.message = field + ": " + e.message;
  e.field = field;
  return e;
}

using StudyArgs = std::variant<LadderStudyArgs, PredictiveArgs>;

struct StudyRequest {
  StudyArgs args;
  bool learnability = false;  // the ladder study's learnability axis (learnability_axis.h)
};

// The request's "study" object (absent: the ladder study with every default) and its
// "learnability" flag (other keys are refused), with errors naming "study.<field>". The
// study's "kind" selects it: absent, the ladder study; "predictive-validity", the
// predictive-validity study (which measures learnability always and refuses the flag).
Result<StudyRequest> ReadStudy(const nlohmann::json& request) {
  nlohmann::json rest = WithoutGenericKeys(request);
  RA_ASSIGN_OR_RETURN(const bool learn, ReadLearnabilityFlag(rest));
  rest.erase("learnability");
  nlohmann::json study = nlohmann::json::object();
  if (rest.contains("study")) {
    study = rest.at("study");
    rest.erase("study");
    if (!study.is_object()) return FieldError("study", "must be a JSON object (StudyConfig or PredictiveStudyConfig)");
  }
  if (!rest.empty()) {
    return FieldError(rest.begin().key(), "unknown key (a study job takes \"study\", \"rewards\" and \"learnability\")");
  }
  if (study.contains("kind")) {
    if (study.at("kind") != kPredictive) {
      return FieldError("study.kind", "must be \"predictive-validity\" (absent: the ladder study)");
    }
    if (learn) {
      return FieldError("learnability", "the predictive-validity study measures learnability at every speed always; "
                                        "leave the field out");
    }
    study.erase("kind");
    auto args = experiments::PredictiveArgsFromJson(study);
    if (!args) return std::unexpected(InStudy(args.error()));
    return StudyRequest{std::move(*args), false};
  }
  auto args = experiments::LadderStudyArgsFromJson(study);
  if (!args) return std::unexpected(InStudy(args.error()));
  return StudyRequest{std::move(*args), learn};
}

nlohmann::json StudyJson(const StudyArgs& args) {
  if (const auto* p = std::get_if<PredictiveArgs>(&args)) {
    nlohmann::json j = experiments::ToJson(*p);
    j["kind"] = kPredictive;
    return j;
  }
  return experiments::ToJson(std::get<LadderStudyArgs>(args));
}

// The ladder study ranks every reward together: one ranking's candidates, within the
// server's per-job reward cap as before the predictive study raised the study's.
Status CheckLadderRewards(int rewards, const JobLimits& limits) {
  const int max = std::min(mcts::kMaxCandidates, limits.max_rewards);
  if (rewards <= max) return {};
  return FieldError("rewards", "a ladder study job takes 2 to " + std::to_string(max) + " rewards, got " +
                                   std::to_string(rewards) + " (the predictive-validity study takes up to " +
                                   std::to_string(limits.max_study_rewards) + ")");
}

Result<std::vector<experiments::StudyReward>> Rewards(const nlohmann::json& config) {
  std::vector<experiments::StudyReward> out;
  for (const auto& entry : config.at("rewards")) {
    RA_ASSIGN_OR_RETURN(auto compiled, CompileEntry(entry));
    const std::string name = entry.at("name").get<std::string>();
    out.push_back({name, name, compiled});
  }
  return out;
}

// The rewards' names, also appended to the study's spec list (its report names each one).
template <class RewardList>
std::vector<std::string> NamesInto(const RewardList& rewards, std::vector<std::string>& specs) {
  std::vector<std::string> names;
  for (const auto& r : rewards) {
    names.push_back(r.name);
    specs.push_back(r.name);
  }
  return names;
}

// The simulator steps of measuring every reward's learnability at the ladder study's base
// config (its speed ladder's ranking config).
double LadderLearnabilitySteps(const LadderStudyArgs& a, int rewards) {
  const mcts::RankConfig rc = experiments::StudyRankConfig(a, a.rollouts.front(), false);
  return rewards * learnability::LearnabilitySimSteps({}, rc.mcts.iterations, rc.mcts.depth, rc.tracks);
}

Result<JobOutput> RunLadder(const JobContext& ctx, LadderStudyArgs a, bool learn) {
  a.threads = ctx.threads;
  a.command_line = "POST /v1/jobs {\"kind\": \"study\", …}";
  RA_ASSIGN_OR_RETURN(auto rewards, Rewards(ctx.config));
  const std::vector<std::string> names = NamesInto(rewards, a.specs);
  RA_ASSIGN_OR_RETURN(auto levels, experiments::StudyDqnLevels(a));
  experiments::LadderStudyExecutors executors;
  executors.cancel = ctx.control.cancel;
  if (ctx.tasks != nullptr) {
    executors.episodes = EpisodeTaskExecutor(*ctx.tasks, {{"task", "episodes"}});
    executors.trainings = TrainingTaskExecutor(*ctx.tasks, names);
  }
  const auto progress = JobProgress(ctx.control, PhaseWeights(a, static_cast<int>(rewards.size()), levels));
  RA_ASSIGN_OR_RETURN(auto study, experiments::RunLadderStudy(a, rewards, progress, executors));
  if (ctx.control.Cancelled()) return MakeError(ErrorKind::kCancelled, "cancelled", "cancelled");
  JobOutput out;
  out.result = experiments::LadderStudyJson(study);
  for (const auto& side : study.sides) out.sim_steps += side.speed_ladder->sim_steps + side.budget_ladder->sim_steps;
  out.artifacts.push_back({"results.md", "report", "text/markdown", experiments::LadderStudyMarkdown(study), ""});
  RA_ASSIGN_OR_RETURN(auto plots, experiments::LadderStudyPlots(out.result));
  for (auto& plot : plots) out.artifacts.push_back({plot.name, "report", "image/svg+xml", std::move(plot.svg), ""});
  if (learn) {
    // After the plots: the axis is beside the study's results, not part of its figures.
    std::vector<learnability::LearnabilityCandidate> candidates;
    for (const auto& r : rewards) candidates.push_back({r.name, r.reward});
    RA_ASSIGN_OR_RETURN(auto axis,
                        LearnabilityAxis(*study.sides.front().speed_report, candidates, ctx.control.cancel));
    out.sim_steps += axis.at("sim_steps").get<std::int64_t>();
    out.result["learnability"] = std::move(axis);
  }
  return out;
}

Result<JobOutput> RunPredictive(const JobContext& ctx, PredictiveArgs a) {
  a.threads = ctx.threads;
  a.command_line = "POST /v1/jobs {\"kind\": \"study\", \"study\": {\"kind\": \"predictive-validity\", …}}";
  RA_ASSIGN_OR_RETURN(auto rewards, Rewards(ctx.config));
  const std::vector<std::string> names = NamesInto(rewards, a.specs);
  experiments::PredictiveExecutors executors;
  executors.cancel = ctx.control.cancel;
  if (ctx.tasks != nullptr) {
    executors.episodes = EpisodeTaskExecutor(*ctx.tasks, {{"task", "episodes"}});
    executors.trainings = TrainingTaskExecutor(*ctx.tasks, names);
  }
  RA_ASSIGN_OR_RETURN(auto work, EstimatePredictiveWork(a, static_cast<int>(rewards.size())));
  const auto progress = JobProgress(
      ctx.control, {work.planner_sim_steps + work.learnability_sim_steps, work.train_steps * kSimStepsPerTrainStep});
  RA_ASSIGN_OR_RETURN(auto raw, experiments::RunPredictiveStudy(a, rewards, progress, nullptr, executors));
  if (ctx.control.Cancelled()) return MakeError(ErrorKind::kCancelled, "cancelled", "cancelled");
  const experiments::PredictiveScores scores = experiments::ScorePredictive(raw);
  JobOutput out;
  out.result = experiments::PredictiveJson(raw, scores);
  out.artifacts.push_back({"results.md", "report", "text/markdown", experiments::PredictiveMarkdown(raw, scores), ""});
  RA_ASSIGN_OR_RETURN(auto plots, experiments::PredictivePlots(scores, raw.names));
  for (auto& plot : plots) out.artifacts.push_back({plot.name, "report", "image/svg+xml", std::move(plot.svg), ""});
  return out;
}

class StudyKind final : public JobKind {
 public:
  std::string_view Name() const override { return "study"; }
  int MinRewards() const override { return 2; }
  // The ladder study's own cap is checked with its work (CheckLadderRewards).
  int MaxRewards() const override { return 1000; }
  int RewardCap(const JobLimits& limits) const override { return std::min(MaxRewards(), limits.max_study_rewards); }

  Result<nlohmann::json> Normalize(const nlohmann::json& request, const JobLimits&) const override {
    RA_ASSIGN_OR_RETURN(auto r, ReadStudy(request));
    nlohmann::json normalised = {{"study", StudyJson(r.args)}};
    // Only when true, so the configs (and cache keys) of existing study jobs are unchanged.
    if (r.learnability) normalised["learnability"] = true;
    return normalised;
  }

  // Its planner work and agents, summed: a study's own totals (CheckStudyWork and
  // CheckPredictiveWork, which check the environment of every level too).
  Status DeclareWork(const nlohmann::json& config, JobWork& work) const override {
    RA_ASSIGN_OR_RETURN(auto r, ReadStudy(config));
    const StudyArgs& a = r.args;
    const int rewards = static_cast<int>(config.at("rewards").size());
    if (const auto* p = std::get_if<PredictiveArgs>(&a)) {
      work.own_checks.push_back([p = *p, rewards](const JobLimits& limits) {
        return CheckPredictiveWork(p, rewards, limits);
      });
      return {};
    }
    work.own_checks.push_back(
        [l = std::get<LadderStudyArgs>(a), rewards, learn = r.learnability](const JobLimits& limits) -> Status {
          RA_TRY(CheckLadderRewards(rewards, limits));
          return CheckStudyWork(l, rewards, limits, learn ? LadderLearnabilitySteps(l, rewards) : 0);
        });
    return {};
  }

  Result<JobOutput> Run(const JobContext& ctx) const override {
    RA_ASSIGN_OR_RETURN(auto r, ReadStudy(ctx.config));
    if (auto* p = std::get_if<PredictiveArgs>(&r.args)) return RunPredictive(ctx, std::move(*p));
    return RunLadder(ctx, std::move(std::get<LadderStudyArgs>(r.args)), r.learnability);
  }

  // {"task": "episodes", …} (episode_task_executor.h) or {"task": "training", …}
  // (experiments/ranking_agreement/training_tasks.h), whichever study made them.
  Result<nlohmann::json> RunTask(const JobContext& ctx, const nlohmann::json& spec) const override {
    const std::string task = spec.is_object() && spec.contains("task") && spec.at("task").is_string()
                                 ? spec.at("task").get<std::string>()
                                 : "";
    if (task == "episodes") return RunEpisodeTask(ctx, spec);
    if (task == "training") return RunTrainingTask(ctx, spec);
    return MakeError(ErrorKind::kInternal, "bad_task", "a study task is \"episodes\" or \"training\"");
  }
};

}  // namespace

void RegisterStudyKind(JobKindRegistry& registry) { registry.Add(std::make_shared<StudyKind>()); }

}  // namespace ra::service
