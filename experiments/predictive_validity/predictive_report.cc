// results.json and results.md of the predictive-validity study, and the raw measurements
// read back from results.json (`experiment predictive-validity --rescore`).
#include <cmath>

#include <fmt/format.h>

#include "common/stats.h"
#include "experiments/predictive_validity/predictive_study.h"
#include "learnability/learner_order.h"

namespace ra::experiments {
namespace {

nlohmann::json JsonNum(double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr); }
double JsonNumFrom(const nlohmann::json& j) { return j.is_number() ? j.get<double>() : NAN; }

nlohmann::json JsonDoubles(const std::vector<double>& xs) {
  nlohmann::json out = nlohmann::json::array();
  for (double x : xs) out.push_back(JsonNum(x));
  return out;
}

std::vector<double> JsonDoublesFrom(const nlohmann::json& j) {
  std::vector<double> out;
  if (j.is_array()) {
    for (const auto& x : j) out.push_back(JsonNumFrom(x));
  }
  return out;
}

nlohmann::json ConfigJson(const PredictiveArgs& a) {
  return {{"speeds", a.speeds},
          {"tracks", a.tracks},
          {"seed0", a.seed0},
          {"dqn_steps", a.dqn_steps},
          {"train_seeds", a.train_seeds},
          {"probe_fraction", a.probe_fraction},
          {"probe_step", ProbeStep(a)},
          {"dqn_variant", "steering"},
          {"paper_agent", a.paper_agent},
          {"paper_speed", a.paper_speed},
          {"paper_frame_stack", a.paper_frame_stack},
          {"planner", mcts::ToJson(PinnedPlanner(a))},
          {"learnability", learnability::ToJson(a.learnability)},
          {"max_steps", a.max_steps},
          {"bootstrap", a.bootstrap},
          {"agents_from", a.agents_from}};
}

nlohmann::json RewardLevelJson(const std::string& name, const RewardLevel& x) {
  return {{"name", name},
          {"planner_steps", JsonNum(x.planner_steps)},
          {"planner_abs_d", JsonNum(x.planner_abs_d)},
          {"planner_cpu_s", JsonNum(x.planner_cpu_s)},
          {"effective_horizon", x.effective_horizon},
          {"greedy_fraction_1", JsonNum(x.greedy_fraction_1)},
          {"action_gap", JsonNum(x.action_gap)},
          {"learnability_cpu_s", JsonNum(x.learnability_cpu_s)},
          {"dqn_steps", JsonDoubles(x.dqn_steps)},
          {"dqn_abs_d", JsonDoubles(x.dqn_abs_d)},
          {"probe_steps", JsonDoubles(x.probe_steps)},
          {"probe_abs_d", JsonDoubles(x.probe_abs_d)},
          {"train_cpu_s", JsonNum(x.train_cpu_s)},
          {"probe_cpu_s", JsonNum(x.probe_cpu_s)},
          {"paper_steps", JsonDoubles(x.paper_steps)},
          {"paper_abs_d", JsonDoubles(x.paper_abs_d)},
          {"paper_train_cpu_s", JsonNum(x.paper_train_cpu_s)}};
}

RewardLevel RewardLevelFrom(const nlohmann::json& j) {
  RewardLevel x;
  x.planner_steps = JsonNumFrom(j.value("planner_steps", nlohmann::json()));
  x.planner_abs_d = JsonNumFrom(j.value("planner_abs_d", nlohmann::json()));
  x.planner_cpu_s = JsonNumFrom(j.value("planner_cpu_s", nlohmann::json()));
  x.effective_horizon = j.value("effective_horizon", 0);
  x.greedy_fraction_1 = JsonNumFrom(j.value("greedy_fraction_1", nlohmann::json()));
  x.action_gap = JsonNumFrom(j.value("action_gap", nlohmann::json()));
  x.learnability_cpu_s = JsonNumFrom(j.value("learnability_cpu_s", nlohmann::json()));
  x.dqn_steps = JsonDoublesFrom(j.value("dqn_steps", nlohmann::json()));
  x.dqn_abs_d = JsonDoublesFrom(j.value("dqn_abs_d", nlohmann::json()));
  x.probe_steps = JsonDoublesFrom(j.value("probe_steps", nlohmann::json()));
  x.probe_abs_d = JsonDoublesFrom(j.value("probe_abs_d", nlohmann::json()));
  x.train_cpu_s = JsonNumFrom(j.value("train_cpu_s", nlohmann::json()));
  x.probe_cpu_s = JsonNumFrom(j.value("probe_cpu_s", nlohmann::json()));
  x.paper_steps = JsonDoublesFrom(j.value("paper_steps", nlohmann::json()));
  x.paper_abs_d = JsonDoublesFrom(j.value("paper_abs_d", nlohmann::json()));
  x.paper_train_cpu_s = JsonNumFrom(j.value("paper_train_cpu_s", nlohmann::json()));
  return x;
}

std::string Signed(double x) { return std::isfinite(x) ? fmt::format("{:+.2f}", x) : "n/a"; }

std::string WithCi(double v, double lo, double hi) {
  return fmt::format("{} [{}, {}]", Signed(v), Signed(lo), Signed(hi));
}

}  // namespace

nlohmann::json PredictiveJson(const PredictiveRaw& raw, const PredictiveScores& scores) {
  nlohmann::json j;
  j["study"] = "predictive-validity";
  j["command_line"] = raw.args.command_line;
  j["config"] = ConfigJson(raw.args);
  j["learner_order_rule"] = learnability::LearnerOrderRule();
  j["rewards"] = raw.names;
  j["raw"] = nlohmann::json::array();
  for (std::size_t l = 0; l < raw.levels.size(); ++l) {
    nlohmann::json level = {{"speed", raw.args.speeds[l]}, {"rewards", nlohmann::json::array()}};
    for (std::size_t r = 0; r < raw.names.size(); ++r) {
      level["rewards"].push_back(RewardLevelJson(raw.names[r], raw.levels[l][r]));
    }
    j["raw"].push_back(std::move(level));
  }
  j["columns"] = nlohmann::json::array();
  for (const ScoredLevel& c : scores.columns) {
    nlohmann::json col = {{"label", c.label},
                          {"target", c.target},
                          {"trained", JsonDoubles(c.trained)},
                          {"trained_cpu_s", JsonNum(c.trained_cpu_s)},
                          {"predicted_learner_order", c.predicted_order},
                          {"predictors", nlohmann::json::object()}};
    for (const std::string& p : PredictorNames()) {
      const RankAgreement& a = c.agreement.at(p);
      col["predictors"][p] = {{"tau", JsonNum(a.tau)},
                              {"tau_ci95", {JsonNum(a.tau_lo), JsonNum(a.tau_hi)}},
                              {"rho", JsonNum(a.rho)},
                              {"rho_ci95", {JsonNum(a.rho_lo), JsonNum(a.rho_hi)}},
                              {"resamples_defined", a.defined},
                              {"cpu_s", JsonNum(c.cpu_s.at(p))},
                              {"scores", JsonDoubles(c.predicted.at(p))}};
    }
    j["columns"].push_back(std::move(col));
  }
  j["total_cpu_s"] = JsonNum(raw.total_cpu_s);
  return j;
}

Result<PredictiveRaw> PredictiveRawFromJson(const nlohmann::json& j) {
  if (!j.is_object() || j.value("study", "") != "predictive-validity" || !j.contains("config") ||
      !j.contains("raw") || !j.contains("rewards")) {
    return MakeError(ErrorKind::kInvalidArgument, "bad_results", "not a predictive-validity results.json");
  }
  PredictiveRaw raw;
  const nlohmann::json& c = j.at("config");
  PredictiveArgs& a = raw.args;
  a.speeds = c.value("speeds", a.speeds);
  a.tracks = c.value("tracks", a.tracks);
  a.seed0 = c.value("seed0", a.seed0);
  a.dqn_steps = c.value("dqn_steps", a.dqn_steps);
  a.train_seeds = c.value("train_seeds", a.train_seeds);
  a.probe_fraction = c.value("probe_fraction", a.probe_fraction);
  a.paper_agent = c.value("paper_agent", a.paper_agent);
  a.paper_speed = c.value("paper_speed", a.paper_speed);
  a.paper_frame_stack = c.value("paper_frame_stack", a.paper_frame_stack);
  a.max_steps = c.value("max_steps", a.max_steps);
  a.bootstrap = c.value("bootstrap", a.bootstrap);
  a.agents_from = c.value("agents_from", a.agents_from);
  if (c.contains("planner")) {
    RA_ASSIGN_OR_RETURN(mcts::MctsConfig m, mcts::MctsConfigFromJson(c.at("planner")));
    a.iterations = m.iterations;
    a.depth = m.depth;
    a.gamma = m.gamma;
    a.rollout = m.rollout;
  }
  if (c.contains("learnability")) {
    const nlohmann::json& l = c.at("learnability");
    learnability::LearnabilityConfig& lc = a.learnability;
    lc.tracks = l.value("tracks", lc.tracks);
    lc.planner_states = l.value("planner_states", lc.planner_states);
    lc.random_states = l.value("random_states", lc.random_states);
    lc.prefix_steps = l.value("prefix_steps", lc.prefix_steps);
    lc.rollouts = l.value("rollouts", lc.rollouts);
    lc.max_k = l.value("max_k", lc.max_k);
    lc.threshold = l.value("threshold", lc.threshold);
    lc.optimal_z = l.value("optimal_z", lc.optimal_z);
    lc.seed = l.value("seed", lc.seed);
    lc.bootstrap_resamples = l.value("bootstrap_resamples", lc.bootstrap_resamples);
  }
  a.command_line = j.value("command_line", "");
  raw.names = j.at("rewards").get<std::vector<std::string>>();
  for (const auto& level : j.at("raw")) {
    std::vector<RewardLevel> rows;
    for (const auto& r : level.at("rewards")) rows.push_back(RewardLevelFrom(r));
    if (rows.size() != raw.names.size()) {
      return MakeError(ErrorKind::kInvalidArgument, "bad_results", "a level does not list every reward");
    }
    raw.levels.push_back(std::move(rows));
  }
  if (raw.levels.size() != a.speeds.size() || raw.names.size() < 2) {
    return MakeError(ErrorKind::kInvalidArgument, "bad_results", "the raw levels do not match the speeds");
  }
  raw.total_cpu_s = JsonNumFrom(j.value("total_cpu_s", nlohmann::json()));
  return raw;
}

std::string PredictiveMarkdown(const PredictiveRaw& raw, const PredictiveScores& scores) {
  const PredictiveArgs& a = raw.args;
  std::string md = "# Predictive validity: which cheap predictor orders rewards as trained agents do?\n\n";
  md += "Generated by `" + a.command_line + "` (docs/learnability.md, \"The predictive-validity study\").\n\n";
  md += fmt::format(
      "{} rewards; speeds {}; {} evaluation tracks (seeds {}…) shared by planner, learnability and agents; "
      "steering DQN, {} training seeds × {} steps per reward and level; the probe is the same training "
      "evaluated at step {}; ",
      raw.names.size(), fmt::join(a.speeds, ", "), a.tracks, a.seed0, a.train_seeds, a.dqn_steps, ProbeStep(a));
  if (a.paper_agent) {
    md += fmt::format("the paper-faithful agent (spec observation, {} frames) at {:g} m/s; ", a.paper_frame_stack,
                      a.paper_speed);
  }
  md += fmt::format("planner pinned at K = {}, H = {}, γ = {}, {} rollouts, fixed per-decision budget. ",
                    a.iterations, a.depth, a.gamma, mcts::RolloutName(a.rollout));
  if (!a.agents_from.empty()) {
    md += "The agents (DQN, probe, paper agent) are those of `" + a.agents_from +
          "`, not trained again; only the planner and learnability were measured. ";
  }
  md += fmt::format("Total {:.0f} CPU-s.\n\n", raw.total_cpu_s);
  md += "Combined rule: " + learnability::LearnerOrderRule() + ".\n\n";
  md += "τ is Kendall's τ-b, ρ Spearman's, each against the agents' strict order (mean steps, then |d|), "
        "with a 95 % percentile-bootstrap interval over rewards; CPU-s is per reward (the predictor's own "
        "measurement; the combined rule's is the planner's, whose numbers it reads).\n\n";
  for (const ScoredLevel& c : scores.columns) {
    md += fmt::format("## {} — against the {}\n\n", c.label, c.target);
    md += "| predictor | τ [95 % CI] | ρ [95 % CI] | CPU-s per reward |\n|---|---|---|---:|\n";
    for (const std::string& p : PredictorNames()) {
      const RankAgreement& g = c.agreement.at(p);
      md += fmt::format("| {} | {} | {} | {:.2f} |\n", p, WithCi(g.tau, g.tau_lo, g.tau_hi),
                        WithCi(g.rho, g.rho_lo, g.rho_hi), c.cpu_s.at(p));
    }
    md += fmt::format("| *training the agents* | | | {:.1f} |\n\n", c.trained_cpu_s);
    md += "Predicted learner order: " + fmt::format("{}", fmt::join(c.predicted_order, " > ")) + "\n\n";
  }
  md += "## Measurements per reward and level\n\n";
  md += "| speed | reward | planner steps | planner abs d (m) | eff. horizon | k=1 | gap/se | probe steps | DQN steps "
        "(mean of seeds) | paper agent steps |\n|---|---|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  for (std::size_t l = 0; l < raw.levels.size(); ++l) {
    for (std::size_t r = 0; r < raw.names.size(); ++r) {
      const RewardLevel& x = raw.levels[l][r];
      md += fmt::format("| {:g} | {} | {:.1f} | {:.3f} | {} | {:.2f} | {:.2f} | {:.1f} | {:.1f} | {} |\n",
                        a.speeds[l], raw.names[r], x.planner_steps, x.planner_abs_d, x.effective_horizon,
                        x.greedy_fraction_1, x.action_gap, Mean(x.probe_steps), Mean(x.dqn_steps),
                        x.paper_steps.empty() ? std::string("") : fmt::format("{:.1f}", Mean(x.paper_steps)));
    }
  }
  return md;
}

}  // namespace ra::experiments
