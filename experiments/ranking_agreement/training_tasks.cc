#include "experiments/ranking_agreement/training_tasks.h"

#include <atomic>
#include <memory>

#include "common/cpu_time.h"
#include "common/parallel.h"
#include "common/wire_double.h"
#include "dqn/dqn_policy.h"
#include "dqn/trainer.h"

namespace ra::experiments {

Result<TrainedAgent> RunTrainingUnit(const StudyReward& reward, const TrainingUnit& unit, const RunControl& control) {
  TrainedAgent out;
  const sim::EvaluationPlan plan{unit.config.env, unit.eval_seed0, unit.eval_tracks, 1};
  double cpu0 = ThreadCpuSeconds();
  dqn::CurveEvaluation probe;
  RunControl train_control = control;
  if (unit.probe_at > 0) {
    probe = {{unit.probe_at}, plan, reward.name};
    // The trainer reports progress right after the step's evaluation, on this thread: the
    // first report at or past the probe's step is the probe's own cost.
    const double probe_fraction = static_cast<double>(unit.probe_at) / static_cast<double>(unit.config.steps);
    train_control.on_progress = [&out, &control, cpu0, probe_fraction](double f) {
      if (f >= probe_fraction && out.probe_cpu_s == 0) out.probe_cpu_s = ThreadCpuSeconds() - cpu0;
      control.Progress(f);
    };
  }
  RA_ASSIGN_OR_RETURN(dqn::TrainResult trained, dqn::Train(reward.reward, unit.config, train_control, probe));
  out.train_cpu_s = ThreadCpuSeconds() - cpu0;
  out.env_steps = trained.env_steps;
  if (unit.probe_at > 0) {
    if (trained.curve.evaluations.size() != 1) {
      return MakeError(ErrorKind::kInternal, "no_probe", "the training probe was not evaluated");
    }
    out.probe_steps = std::move(trained.curve.evaluations.front().stats.steps);
    out.probe_abs_d = std::move(trained.curve.evaluations.front().stats.abs_d);
  }
  cpu0 = ThreadCpuSeconds();
  auto net = std::make_shared<const dqn::Mlp>(std::move(trained.network));
  RA_ASSIGN_OR_RETURN(sim::PolicyStats stats, dqn::Evaluate(net, reward.name, reward.reward, plan, control));
  out.eval_cpu_s = ThreadCpuSeconds() - cpu0;
  out.steps = std::move(stats.steps);
  out.abs_d = std::move(stats.abs_d);
  return out;
}

Result<std::vector<TrainedAgent>> RunTrainingUnitsHere(const std::vector<StudyReward>& rewards,
                                                       const std::vector<TrainingUnit>& units, int threads,
                                                       const std::function<void(int)>& units_done,
                                                       const RunControl& control) {
  std::vector<Result<TrainedAgent>> runs(units.size(), MakeError(ErrorKind::kInternal, "not_run", "not run"));
  ParallelFor(units.size(), threads, [&](std::size_t i) {
    const TrainingUnit& u = units[i];
    runs[i] = RunTrainingUnit(rewards[static_cast<std::size_t>(u.reward)], u, control);
    if (units_done) units_done(1);
  });
  std::vector<TrainedAgent> out;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    if (!runs[i]) {
      Error e = runs[i].error();
      e.message = "training " + rewards[static_cast<std::size_t>(units[i].reward)].name + " (seed " +
                  std::to_string(units[i].config.seed) + "): " + e.message;
      return std::unexpected(std::move(e));
    }
    out.push_back(std::move(*runs[i]));
  }
  return out;
}

nlohmann::json ToJson(const TrainingUnit& unit, const std::string& reward_name) {
  nlohmann::json j = {{"reward", reward_name},
                      {"dqn", dqn::ToJson(unit.config)},
                      {"eval_tracks", {{"seed", unit.eval_seed0}, {"count", unit.eval_tracks}}}};
  if (unit.probe_at > 0) j["probe_at"] = unit.probe_at;
  return j;
}

Result<NamedTrainingUnit> TrainingUnitFromJson(const nlohmann::json& j) {
  if (!j.is_object() || !j.contains("reward") || !j.at("reward").is_string() || !j.contains("dqn") ||
      !j.contains("eval_tracks") || !j.at("eval_tracks").is_object()) {
    return MakeError(ErrorKind::kInvalidArgument, "bad_task", "a training task needs reward, dqn and eval_tracks");
  }
  NamedTrainingUnit out;
  out.reward_name = j.at("reward").get<std::string>();
  RA_ASSIGN_OR_RETURN(out.unit.config, dqn::DqnConfigFromJson(j.at("dqn")));
  const nlohmann::json& t = j.at("eval_tracks");
  if (!t.contains("seed") || !t.at("seed").is_number_unsigned() || !t.contains("count") ||
      !t.at("count").is_number_integer() || t.at("count").get<int>() < 1) {
    return MakeError(ErrorKind::kInvalidArgument, "bad_task", "eval_tracks needs seed and count >= 1");
  }
  out.unit.eval_seed0 = t.at("seed").get<std::uint64_t>();
  out.unit.eval_tracks = t.at("count").get<int>();
  if (j.contains("probe_at")) {
    const nlohmann::json& p = j.at("probe_at");
    if (!p.is_number_integer() || p.get<std::int64_t>() < 1 || p.get<std::int64_t>() > out.unit.config.steps) {
      return MakeError(ErrorKind::kInvalidArgument, "bad_task", "probe_at must be a step in [1, dqn.steps]");
    }
    out.unit.probe_at = p.get<std::int64_t>();
  }
  return out;
}

namespace {

nlohmann::json Doubles(const std::vector<double>& xs) {
  nlohmann::json out = nlohmann::json::array();
  for (double x : xs) out.push_back(WireDouble(x));
  return out;
}

Result<std::vector<double>> ReadDoubles(const nlohmann::json& j, const std::string& field) {
  if (!j.is_array()) return MakeError(ErrorKind::kInvalidArgument, "bad_trained_agent", field + " is not an array");
  std::vector<double> out;
  for (const auto& x : j) {
    RA_ASSIGN_OR_RETURN(double v, ReadWireDouble(x, field, "bad_trained_agent"));
    out.push_back(v);
  }
  return out;
}

}  // namespace

nlohmann::json ToJson(const TrainedAgent& a) {
  nlohmann::json j = {{"steps", Doubles(a.steps)},
                      {"abs_d", Doubles(a.abs_d)},
                      {"env_steps", a.env_steps},
                      {"train_cpu_s", WireDouble(a.train_cpu_s)},
                      {"eval_cpu_s", WireDouble(a.eval_cpu_s)}};
  if (!a.probe_steps.empty()) {
    j["probe"] = {{"steps", Doubles(a.probe_steps)}, {"abs_d", Doubles(a.probe_abs_d)},
                  {"cpu_s", WireDouble(a.probe_cpu_s)}};
  }
  return j;
}

Result<TrainedAgent> TrainedAgentFromJson(const nlohmann::json& j) {
  if (!j.is_object() || !j.contains("steps") || !j.contains("abs_d") || !j.contains("env_steps") ||
      !j.at("env_steps").is_number_integer() || !j.contains("train_cpu_s") || !j.contains("eval_cpu_s")) {
    return MakeError(ErrorKind::kInvalidArgument, "bad_trained_agent",
                     "a trained agent needs steps, abs_d, env_steps, train_cpu_s and eval_cpu_s");
  }
  TrainedAgent a;
  RA_ASSIGN_OR_RETURN(a.steps, ReadDoubles(j.at("steps"), "steps"));
  RA_ASSIGN_OR_RETURN(a.abs_d, ReadDoubles(j.at("abs_d"), "abs_d"));
  if (a.steps.size() != a.abs_d.size()) {
    return MakeError(ErrorKind::kInvalidArgument, "bad_trained_agent", "steps and abs_d differ in length");
  }
  a.env_steps = j.at("env_steps").get<std::int64_t>();
  RA_ASSIGN_OR_RETURN(a.train_cpu_s, ReadWireDouble(j.at("train_cpu_s"), "train_cpu_s", "bad_trained_agent"));
  RA_ASSIGN_OR_RETURN(a.eval_cpu_s, ReadWireDouble(j.at("eval_cpu_s"), "eval_cpu_s", "bad_trained_agent"));
  if (j.contains("probe")) {
    const nlohmann::json& p = j.at("probe");
    if (!p.is_object() || !p.contains("steps") || !p.contains("abs_d") || !p.contains("cpu_s")) {
      return MakeError(ErrorKind::kInvalidArgument, "bad_trained_agent", "a probe needs steps, abs_d and cpu_s");
    }
    RA_ASSIGN_OR_RETURN(a.probe_steps, ReadDoubles(p.at("steps"), "probe.steps"));
    RA_ASSIGN_OR_RETURN(a.probe_abs_d, ReadDoubles(p.at("abs_d"), "probe.abs_d"));
    RA_ASSIGN_OR_RETURN(a.probe_cpu_s, ReadWireDouble(p.at("cpu_s"), "probe.cpu_s", "bad_trained_agent"));
  }
  return a;
}

}  // namespace ra::experiments
