// ScorePredictive: per column (a level, the paper agent's level, the areas) every
// predictor's per-reward score, oriented so that higher predicts a better agent, and its
// rank agreement with the agents' strict order (steps, then |d|, as the ranking orders).
#include <cmath>

#include <fmt/format.h>

#include "common/rng.h"
#include "common/stats.h"
#include "experiments/predictive_validity/predictive_study.h"
#include "experiments/ranking_agreement/compare.h"
#include "learnability/learner_order.h"

namespace ra::experiments {
namespace {

// −rank of the strict order (steps high first, then |d| low first): higher = better.
std::vector<double> OrderScore(const std::vector<std::string>& names, const std::vector<double>& steps,
                               const std::vector<double>& abs_d) {
  const Order o = OrderBy(names, steps, abs_d);
  std::vector<double> out;
  for (int rank : o.rank_of) out.push_back(-static_cast<double>(rank));
  return out;
}

// What one column knows of each reward (a level's values, or the areas' aggregates).
struct ColumnInputs {
  std::vector<double> planner_steps, planner_abs_d, area, greedy, gap;
  std::vector<int> effective_horizon;
  std::vector<double> probe_steps, probe_abs_d, trained_steps, trained_abs_d;
  std::vector<double> planner_cpu, area_cpu, learn_cpu, probe_cpu, train_cpu;
};

ScoredLevel Score(const std::vector<std::string>& names, const ColumnInputs& in, double max_steps,
                  int resamples, std::uint64_t seed) {
  ScoredLevel col;
  col.trained = OrderScore(names, in.trained_steps, in.trained_abs_d);
  const std::vector<double> planner_order = OrderScore(names, in.planner_steps, in.planner_abs_d);
  std::vector<learnability::LearnerRow> rows;
  for (std::size_t r = 0; r < names.size(); ++r) {
    rows.push_back({names[r], in.planner_steps[r] / max_steps, in.planner_abs_d[r],
                    static_cast<int>(-planner_order[r])});
  }
  col.predicted_order = learnability::PredictedLearnerOrder(rows);
  std::vector<double> combined(names.size()), neg_d, neg_h;
  for (std::size_t k = 0; k < col.predicted_order.size(); ++k) {
    for (std::size_t r = 0; r < names.size(); ++r) {
      if (names[r] == col.predicted_order[k]) combined[r] = -static_cast<double>(k + 1);
    }
  }
  for (std::size_t r = 0; r < names.size(); ++r) {
    neg_d.push_back(-in.planner_abs_d[r]);
    neg_h.push_back(-static_cast<double>(in.effective_horizon[r]));
  }
  col.predicted = {{"planner_order", planner_order},
                   {"planner_steps", in.planner_steps},
                   {"planner_abs_d", neg_d},
                   {"ladder_area", in.area},
                   {"effective_horizon", neg_h},
                   {"action_gap", in.gap},
                   {"combined", combined},
                   {"probe", OrderScore(names, in.probe_steps, in.probe_abs_d)}};
  std::uint64_t stream = 0;
  for (const std::string& p : PredictorNames()) {
    col.agreement[p] = AgreeOverRewards(col.predicted.at(p), col.trained, resamples, MixSeed(seed, ++stream));
  }
  // The combined rule's cost is that of what it reads (learner_order.h): the planner's.
  const double planner = Mean(in.planner_cpu), learn = Mean(in.learn_cpu);
  col.cpu_s = {{"planner_order", planner}, {"planner_steps", planner}, {"planner_abs_d", planner},
               {"ladder_area", Mean(in.area_cpu)}, {"effective_horizon", learn}, {"action_gap", learn},
               {"combined", planner}, {"probe", Mean(in.probe_cpu)}};
  col.trained_cpu_s = Mean(in.train_cpu);
  return col;
}

}  // namespace

const std::vector<std::string>& PredictorNames() {
  static const std::vector<std::string> names = {"planner_order",     "planner_steps", "planner_abs_d",
                                                 "ladder_area",       "effective_horizon", "action_gap",
                                                 "combined",          "probe"};
  return names;
}

PredictiveScores ScorePredictive(const PredictiveRaw& raw) {
  const PredictiveArgs& a = raw.args;
  const std::size_t n = raw.names.size(), levels = raw.levels.size();
  const double max_steps = a.max_steps;
  // Areas: the trapezoid under mean steps / max_steps over equally spaced levels (as the
  // ladder's AUC), |d| and the learnability values averaged, costs summed over levels.
  ColumnInputs areas;
  const auto area_of = [&](const auto& value) {
    std::vector<double> out(n, 0.0);
    for (std::size_t r = 0; r < n; ++r) {
      for (std::size_t l = 0; l + 1 < levels; ++l) {
        out[r] += 0.5 * (value(raw.levels[l][r]) + value(raw.levels[l + 1][r])) / max_steps;
      }
      out[r] /= static_cast<double>(levels - 1);
    }
    return out;
  };
  const auto mean_of = [&](const auto& value) {
    std::vector<double> out(n, 0.0);
    for (std::size_t r = 0; r < n; ++r) {
      for (std::size_t l = 0; l < levels; ++l) out[r] += value(raw.levels[l][r]) / static_cast<double>(levels);
    }
    return out;
  };
  const auto sum_of = [&](const auto& value) {
    std::vector<double> out = mean_of(value);
    for (double& x : out) x *= static_cast<double>(levels);
    return out;
  };
  using RL = RewardLevel;
  const std::vector<double> area = area_of([](const RL& x) { return x.planner_steps; });
  PredictiveScores out;
  std::uint64_t column_seed = 0;
  const auto level_inputs = [&](std::size_t l, bool paper) {
    ColumnInputs in;
    in.area = area;
    in.area_cpu = sum_of([](const RL& x) { return x.planner_cpu_s; });
    for (const RL& x : raw.levels[l]) {
      in.planner_steps.push_back(x.planner_steps);
      in.planner_abs_d.push_back(x.planner_abs_d);
      in.greedy.push_back(x.greedy_fraction_1);
      in.gap.push_back(x.action_gap);
      in.effective_horizon.push_back(x.effective_horizon);
      in.probe_steps.push_back(Mean(x.probe_steps));
      in.probe_abs_d.push_back(Mean(x.probe_abs_d));
      in.trained_steps.push_back(Mean(paper ? x.paper_steps : x.dqn_steps));
      in.trained_abs_d.push_back(Mean(paper ? x.paper_abs_d : x.dqn_abs_d));
      in.planner_cpu.push_back(x.planner_cpu_s);
      in.learn_cpu.push_back(x.learnability_cpu_s);
      in.probe_cpu.push_back(x.probe_cpu_s);
      in.train_cpu.push_back(paper ? x.paper_train_cpu_s : x.train_cpu_s);
    }
    return in;
  };
  for (std::size_t l = 0; l < levels; ++l) {
    ScoredLevel col = Score(raw.names, level_inputs(l, false), max_steps, a.bootstrap, MixSeed(a.seed0, ++column_seed));
    col.label = fmt::format("{:g} m/s", a.speeds[l]);
    col.target = "steering DQN";
    out.columns.push_back(std::move(col));
  }
  if (a.paper_agent) {
    for (std::size_t l = 0; l < levels; ++l) {
      if (a.speeds[l] != a.paper_speed) continue;
      ScoredLevel col = Score(raw.names, level_inputs(l, true), max_steps, a.bootstrap, MixSeed(a.seed0, 50));
      col.label = fmt::format("{:g} m/s", a.speeds[l]);
      col.target = "paper agent (spec, " + std::to_string(a.paper_frame_stack) + " frames)";
      out.columns.push_back(std::move(col));
    }
  }
  areas.planner_steps = area;
  areas.area = area;
  areas.planner_abs_d = mean_of([](const RL& x) { return x.planner_abs_d; });
  areas.greedy = mean_of([](const RL& x) { return x.greedy_fraction_1; });
  areas.gap = mean_of([](const RL& x) { return x.action_gap; });
  for (double h : sum_of([](const RL& x) { return static_cast<double>(x.effective_horizon); })) {
    areas.effective_horizon.push_back(static_cast<int>(std::lround(h)));
  }
  areas.probe_steps = area_of([](const RL& x) { return Mean(x.probe_steps); });
  areas.probe_abs_d = mean_of([](const RL& x) { return Mean(x.probe_abs_d); });
  areas.trained_steps = area_of([](const RL& x) { return Mean(x.dqn_steps); });
  areas.trained_abs_d = mean_of([](const RL& x) { return Mean(x.dqn_abs_d); });
  areas.planner_cpu = sum_of([](const RL& x) { return x.planner_cpu_s; });
  areas.area_cpu = areas.planner_cpu;
  areas.learn_cpu = sum_of([](const RL& x) { return x.learnability_cpu_s; });
  areas.probe_cpu = sum_of([](const RL& x) { return x.probe_cpu_s; });
  areas.train_cpu = sum_of([](const RL& x) { return x.train_cpu_s; });
  // The combined rule's achievability on the areas is the area itself (a share already).
  for (double& s : areas.planner_steps) s *= max_steps;
  ScoredLevel col = Score(raw.names, areas, max_steps, a.bootstrap, MixSeed(a.seed0, 99));
  col.label = "areas";
  col.target = "steering DQN";
  col.predicted["planner_steps"] = area;
  out.columns.push_back(std::move(col));
  return out;
}

}  // namespace ra::experiments
