// results.json and results.md of the fixed-speed study, from the computed SpeedStudy.
#include <cmath>
#include <string>

#include <fmt/format.h>

#include "experiments/ranking_agreement/speed_study.h"
#include "mcts/mcts_config.h"

namespace ra::experiments {
namespace {

std::string Tau(double t) { return std::isnan(t) ? "undefined" : fmt::format("{:+.2f}", t); }

nlohmann::json JsonNumber(double v) { return std::isnan(v) ? nlohmann::json() : nlohmann::json(v); }

nlohmann::json ToJson(const KendallTau& k) {
  return {{"tau_b", JsonNumber(k.tau_b)}, {"concordant", k.concordant}, {"discordant", k.discordant}};
}

nlohmann::json ToJson(const DqnRow& d) {
  return {{"mean_steps", d.mean_steps},       {"ci95", {d.ci95.lo, d.ci95.hi}},
          {"median_steps", d.median_steps},   {"success_rate", d.success_rate},
          {"mean_abs_d", d.mean_abs_d},       {"mean_return", d.mean_return},
          {"seed_mean_steps", d.seed_means},  {"sim_steps", d.sim_steps},
          {"wall_s", d.wall_s}};
}

std::string Steps(double mean, const Interval95& ci) {
  return fmt::format("{:.1f} [{:.1f}, {:.1f}]", mean, ci.lo, ci.hi);
}

// "100k" for whole thousands, else the number.
std::string Count(int n) { return n % 1000 == 0 && n >= 1000 ? fmt::format("{}k", n / 1000) : fmt::format("{}", n); }

std::string Join(const std::vector<int>& v, const char* sep) {
  std::string out;
  for (int x : v) out += (out.empty() ? "" : sep) + std::to_string(x);
  return out;
}

// Pairs of rewards τ counts over: n (n − 1) / 2.
std::size_t Pairs(std::size_t n) { return n * (n - 1) / 2; }

mcts::MctsConfig StudyMcts(const SpeedStudy& s) {
  return mcts::MctsConfig{.iterations = s.args.iterations, .decision_budget = mcts::DecisionBudget::kFixed};
}

nlohmann::json LevelJson(const SpeedStudy& s, const SpeedLevel& level) {
  const std::vector<std::string>& names = s.names;
  const Order& mcts_order = level.comparisons.front().first;
  nlohmann::json mcts_json = nlohmann::json::array();
  for (std::size_t r = 0; r < names.size(); ++r) {
    const sim::PolicyStats& m = level.mcts[r].stats;
    mcts_json.push_back({{"reward", names[r]},
                         {"rank", mcts_order.rank_of[r]},
                         {"mean_steps", m.mean_steps},
                         {"ci95", {m.ci95.lo, m.ci95.hi}},
                         {"median_steps", m.median_steps},
                         {"success_rate", m.success_rate},
                         {"mean_abs_d", m.mean_abs_d},
                         {"mean_return", m.mean_return},
                         {"separated_from_next", level.mcts[r].separated_from_next},
                         {"sim_steps", m.sim_steps},
                         {"wall_s", m.wall_s}});
  }
  nlohmann::json dqn_json = nlohmann::json::object();
  for (std::size_t v = 0; v < s.variants.size(); ++v) {
    const Comparison& c = level.comparisons[v];
    nlohmann::json rows = nlohmann::json::array();
    for (std::size_t r = 0; r < names.size(); ++r) {
      nlohmann::json row = ToJson(level.dqn[v][r]);
      row["reward"] = names[r];
      row["rank"] = c.second.rank_of[r];
      rows.push_back(row);
    }
    dqn_json[s.variants[v].variant.name] = {{"order", c.second.names},
                                            {"rows", rows},
                                            {"kendall_tau_b_steps", ToJson(c.steps)},
                                            {"kendall_tau_orders", ToJson(c.orders)},
                                            {"kendall_tau_b_abs_d", ToJson(c.abs_d)}};
  }
  nlohmann::json refs = nlohmann::json::array();
  for (const auto& r : level.references) refs.push_back(sim::ToJson(r));
  return {{"speed", level.speed},
          {"mcts", {{"order", mcts_order.names}, {"rows", mcts_json}}},
          {"dqn", dqn_json},
          {"references", refs},
          {"mcts_wall_s", level.mcts_wall_s},
          {"mcts_sim_steps", level.mcts_sim_steps},
          {"dqn_eval_wall_s", level.dqn_eval_wall_s},
          {"dqn_eval_sim_steps", level.dqn_eval_sim_steps}};
}

// Training cost over every variant's agents.
struct TrainingCost {
  double elapsed_s = 0, summed_s = 0;
  std::int64_t steps = 0;
  std::size_t runs = 0;
};

TrainingCost Training(const SpeedStudy& s) {
  TrainingCost c;
  for (const VariantAgents& v : s.variants) {
    c.elapsed_s += v.elapsed_s;
    for (const dqn::TrainResult& t : v.agents) {
      c.summed_s += t.wall_s;
      c.steps += t.env_steps;
      ++c.runs;
    }
  }
  return c;
}

// Evaluation and ranking cost over every speed.
struct SpeedCost {
  double dqn_eval_wall_s = 0, mcts_wall_s = 0;
  std::int64_t dqn_eval_steps = 0, mcts_steps = 0;
};

SpeedCost Speeds(const SpeedStudy& s) {
  SpeedCost c;
  for (const SpeedLevel& l : s.levels) {
    c.dqn_eval_wall_s += l.dqn_eval_wall_s;
    c.dqn_eval_steps += l.dqn_eval_sim_steps;
    c.mcts_wall_s += l.mcts_wall_s;
    c.mcts_steps += l.mcts_sim_steps;
  }
  return c;
}

std::string LevelHeading(const SpeedStudy& s, const SpeedLevel& level) {
  return fmt::format("\n## Speed {} m/s{}\n\n", level.speed,
                     level.speed == s.train_speed ? " (training speed)"
                                                  : fmt::format(" (agents trained at {} m/s)", s.train_speed));
}

std::string OrdersTable(const SpeedStudy& s, const SpeedLevel& level) {
  std::string t = "| order | MCTS |";
  for (const auto& v : s.variants) t += " " + v.variant.label + " |";
  t += "\n|---|---|";
  for (std::size_t v = 0; v < s.variants.size(); ++v) t += "---|";
  t += "\n";
  const Order& mcts_order = level.comparisons.front().first;
  for (std::size_t k = 0; k < s.names.size(); ++k) {
    t += fmt::format("| {} | {} |", k + 1, mcts_order.names[k]);
    for (const auto& c : level.comparisons) t += " " + c.second.names[k] + " |";
    t += "\n";
  }
  return t;
}

std::string TauList(const SpeedStudy& s, const SpeedLevel& level) {
  std::string t = "\nKendall τ between MCTS and each DQN variant — τ-b on mean steps (undefined when one "
                  "side ties every reward), τ on the strict orders (steps, then |d|), τ-b on mean |d|:\n\n";
  for (std::size_t v = 0; v < s.variants.size(); ++v) {
    const Comparison& c = level.comparisons[v];
    t += fmt::format("- {}: steps **{}**, orders **{}** ({} concordant / {} discordant of {}), |d| **{}**\n",
                     s.variants[v].variant.label, Tau(c.steps.tau_b), Tau(c.orders.tau_b), c.orders.concordant,
                     c.orders.discordant, Pairs(s.names.size()), Tau(c.abs_d.tau_b));
  }
  return t;
}

std::string RowsTable(const SpeedStudy& s, const SpeedLevel& level) {
  const std::size_t n = s.names.size();
  const Order& mcts_order = level.comparisons.front().first;
  std::string t = "\n| reward | MCTS rank | MCTS mean steps [95% CI] | MCTS success | MCTS \\|d\\| | MCTS vs next |";
  for (const auto& v : s.variants) {
    t += fmt::format(" {0} rank | {0} mean steps [95% CI] | per-seed means | success | \\|d\\| |", v.variant.label);
  }
  t += "\n|---|---|---|---|---|---|";
  for (std::size_t v = 0; v < s.variants.size(); ++v) t += "---|---|---|---|---|";
  t += "\n";
  for (std::size_t r = 0; r < n; ++r) {
    const sim::PolicyStats& m = level.mcts[r].stats;
    const bool last = level.mcts[r].rank == static_cast<int>(n);
    t += fmt::format("| {} | {} | {} | {:.0f}% | {:.3f} | {} |", s.names[r], mcts_order.rank_of[r],
                     Steps(m.mean_steps, m.ci95), 100 * m.success_rate, m.mean_abs_d,
                     last ? "—" : (level.mcts[r].separated_from_next ? "separated" : "not separated"));
    for (std::size_t v = 0; v < s.variants.size(); ++v) {
      const DqnRow& d = level.dqn[v][r];
      std::string seeds;
      for (double x : d.seed_means) seeds += fmt::format("{}{:.0f}", seeds.empty() ? "" : " / ", x);
      t += fmt::format(" {} | {} | {} | {:.0f}% | {:.3f} |", level.comparisons[v].second.rank_of[r],
                       Steps(d.mean_steps, d.ci95), seeds, 100 * d.success_rate, d.mean_abs_d);
    }
    t += "\n";
  }
  return t;
}

std::string LevelMarkdown(const SpeedStudy& s, const SpeedLevel& level) {
  std::string t = LevelHeading(s, level) + OrdersTable(s, level) + TauList(s, level) + RowsTable(s, level);
  if (!level.references.empty()) {
    t += "\nReferences on the same tracks:";
    for (const auto& r : level.references) {
      t += fmt::format(" {} {:.1f} steps (|d| {:.3f});", r.name, r.mean_steps, r.mean_abs_d);
    }
    t += "\n";
  }
  t += fmt::format("\nCompute at this speed: MCTS {:.1f} s elapsed, {} simulator steps; DQN evaluation {:.1f} s "
                   "elapsed (added up over agents), {} simulator steps.\n",
                   level.mcts_wall_s, level.mcts_sim_steps, level.dqn_eval_wall_s, level.dqn_eval_sim_steps);
  return t;
}

std::string Setup(const SpeedStudy& s) {
  const SpeedStudyArgs& a = s.args;
  const dqn::DqnConfig& d = s.variants.front().variant.config;
  const mcts::MctsConfig m = StudyMcts(s);
  std::string md = fmt::format("Command: `{}`\n\n", a.command_line);
  md += fmt::format("- Rewards: the {} paper specs in `{}` ({} … {}).\n", s.names.size(), a.specs_dir,
                    s.names.front(), s.names.back());
  md += fmt::format("- Evaluation tracks: seeds {} … {} ({} tracks, {} steps at most), shared by "
                    "MCTS and DQN; default environment otherwise.\n",
                    a.seed0, a.seed0 + static_cast<std::uint64_t>(a.tracks) - 1, a.tracks, a.max_steps);
  md += fmt::format("- DQN: SPEC defaults ({} ReLU, lr {:g}, γ {:g}, replay {}, batch {}, target sync {}, "
                    "ε {:g}→{:g} over {:g} %), {} steps, training seeds 0 … {} per reward, trained at {} m/s on "
                    "training tracks disjoint from the evaluation seeds; a reward's DQN score is the per-track "
                    "mean over its {} agents. Variants:",
                    Join(d.hidden, "-"), d.lr, d.gamma, Count(d.replay_capacity), d.batch_size,
                    d.target_update_every, d.epsilon_start, d.epsilon_end, 100 * d.epsilon_fraction, a.dqn_steps,
                    a.train_seeds - 1, s.train_speed, a.train_seeds);
  for (const auto& v : s.variants) {
    md += fmt::format(" *{}* (`{}`, {} inputs);", v.variant.label, v.variant.name,
                      v.variant.config.LayerSizes().front());
  }
  md += "\n";
  md += fmt::format("- MCTS: SPEC defaults ({} iterations per decision, c {:g}, rollout depth {}, γ {:g}, {}).\n",
                    m.iterations, m.c, m.depth, m.gamma, m.normalize ? "normalised rewards" : "no normalisation");
  md += "- Orders: by mean steps before leaving the lane, ties by mean |d|.\n";
  return md;
}

std::string Summary(const SpeedStudy& s) {
  std::string md = "\n## Summary\n\n";
  for (const SpeedLevel& level : s.levels) {
    for (std::size_t v = 0; v < s.variants.size(); ++v) {
      const Comparison& c = level.comparisons[v];
      md += fmt::format("- {} m/s, MCTS vs {}: τ-b steps {}, τ orders {}, τ-b |d| {}\n", level.speed,
                        s.variants[v].variant.label, Tau(c.steps.tau_b), Tau(c.orders.tau_b), Tau(c.abs_d.tau_b));
    }
  }
  return md;
}

std::string ComputeTable(const SpeedStudy& s) {
  const TrainingCost train = Training(s);
  const SpeedCost speeds = Speeds(s);
  std::string md = "\n## Compute\n\n| side | wall s | simulator steps |\n|---|---|---|\n";
  md += fmt::format("| DQN training ({} runs; elapsed / summed over runs) | {:.1f} / {:.1f} | {} |\n", train.runs,
                    train.elapsed_s, train.summed_s, train.steps);
  md += fmt::format("| DQN evaluation (all speeds, elapsed, added up over agents) | {:.1f} | {} |\n",
                    speeds.dqn_eval_wall_s, speeds.dqn_eval_steps);
  md += fmt::format("| MCTS ranking (all speeds, references included, elapsed) | {:.1f} | {} |\n", speeds.mcts_wall_s,
                    speeds.mcts_steps);
  md += fmt::format("\nTotal elapsed time {:.1f} s on {} threads.\n", s.total_wall_s, s.threads);
  return md;
}

}  // namespace

nlohmann::json SpeedStudyJson(const SpeedStudy& s) {
  const SpeedStudyArgs& a = s.args;
  nlohmann::json training_json = nlohmann::json::array();
  nlohmann::json variants_json = nlohmann::json::object();
  for (const VariantAgents& v : s.variants) {
    for (std::size_t i = 0; i < v.agents.size(); ++i) {
      const dqn::TrainResult& t = v.agents[i];
      training_json.push_back({{"variant", v.variant.name},
                               {"reward", s.names[i / static_cast<std::size_t>(v.seeds)]},
                               {"seed", t.config.seed},
                               {"episodes", t.episodes},
                               {"wall_s", t.wall_s},
                               {"steps_per_s", t.steps_per_s}});
    }
    variants_json[v.variant.name] = {{"label", v.variant.label}, {"dqn", dqn::ToJson(v.variant.config)}};
  }
  nlohmann::json per_speed = nlohmann::json::array();
  for (const SpeedLevel& level : s.levels) per_speed.push_back(LevelJson(s, level));
  const TrainingCost train = Training(s);
  const SpeedCost speeds = Speeds(s);
  const nlohmann::json config = {{"command", a.command_line},
                                 {"specs", s.paths},
                                 {"tracks", a.tracks},
                                 {"seed0", a.seed0},
                                 {"speeds", a.speeds},
                                 {"max_steps", a.max_steps},
                                 {"train_seeds", a.train_seeds},
                                 {"dqn_variants", variants_json},
                                 {"mcts", mcts::ToJson(StudyMcts(s))},
                                 {"threads", s.threads}};
  // "_summed" of MCTS is kept as a key for old readers: it is elapsed time added up over speeds.
  const nlohmann::json compute = {{"dqn_training_wall_s_elapsed", train.elapsed_s},
                                  {"dqn_training_wall_s_summed", train.summed_s},
                                  {"dqn_training_sim_steps", train.steps},
                                  {"dqn_evaluation_wall_s", speeds.dqn_eval_wall_s},
                                  {"dqn_evaluation_sim_steps", speeds.dqn_eval_steps},
                                  {"mcts_wall_s_summed", speeds.mcts_wall_s},
                                  {"mcts_sim_steps", speeds.mcts_steps},
                                  {"total_wall_s", s.total_wall_s}};
  return {{"config", config}, {"compute", compute}, {"training", training_json}, {"speeds", per_speed}};
}

std::string SpeedStudyMarkdown(const SpeedStudy& s) {
  std::string md = "# Ranking agreement: MCTS vs trained DQN agents\n\n";
  md += "Generated by `rewardaudit experiment ranking-agreement` (experiments/ranking_agreement/speed_study.cc); "
        "every number below is in results.json. README.md in this folder discusses them.\n\n";
  md += Setup(s);
  md += Summary(s);
  for (const SpeedLevel& level : s.levels) md += LevelMarkdown(s, level);
  md += ComputeTable(s);
  return md;
}

}  // namespace ra::experiments
