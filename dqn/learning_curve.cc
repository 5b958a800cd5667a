#include "dqn/learning_curve.h"

#include <cstdio>

namespace ra::dqn {
namespace {

std::string G(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

}  // namespace

nlohmann::json ToJson(const LearningCurve& curve) {
  nlohmann::json episodes = nlohmann::json::array();
  for (const EpisodeRow& e : curve.episodes) {
    episodes.push_back({{"step", e.step},
                        {"seed", e.seed},
                        {"steps", e.steps},
                        {"off_track", e.off_track},
                        {"return", e.total_reward},
                        {"epsilon", e.epsilon}});
  }
  nlohmann::json updates = nlohmann::json::array();
  for (const UpdateRow& u : curve.updates) {
    updates.push_back({{"step", u.step},
                       {"updates", u.updates},
                       {"loss", u.loss},
                       {"mean_q", u.mean_q},
                       {"grad_norm", u.grad_norm},
                       {"epsilon", u.epsilon}});
  }
  nlohmann::json j = {{"episodes", std::move(episodes)}, {"updates", std::move(updates)}};
  if (!curve.evaluations.empty()) {
    nlohmann::json evaluations = nlohmann::json::array();
    for (const EvaluationRow& e : curve.evaluations) {
      nlohmann::json row = sim::ToJson(e.stats);
      row["step"] = e.step;
      evaluations.push_back(std::move(row));
    }
    j["evaluations"] = std::move(evaluations);
  }
  return j;
}

std::string EvaluationsToCsv(const std::vector<EvaluationRow>& rows) {
  std::string out =
      "step,episodes,mean_steps,median_steps,ci95_lo,ci95_hi,success_rate,mean_abs_d,mean_abs_psi,mean_return\n";
  for (const EvaluationRow& r : rows) {
    const sim::PolicyStats& s = r.stats;
    out += std::to_string(r.step) + "," + std::to_string(s.episodes) + "," + G(s.mean_steps) + "," +
           G(s.median_steps) + "," + G(s.ci95.lo) + "," + G(s.ci95.hi) + "," + G(s.success_rate) + "," +
           G(s.mean_abs_d) + "," + G(s.mean_abs_psi) + "," + G(s.mean_return) + "\n";
  }
  return out;
}

std::string ToCsv(const LearningCurve& curve) {
  std::string out = "kind,step,seed,steps,off_track,return,updates,loss,mean_q,grad_norm,epsilon\n";
  std::size_t e = 0, u = 0;
  // Merge by step so the file reads in training order.
  while (e < curve.episodes.size() || u < curve.updates.size()) {
    const bool take_episode =
        u >= curve.updates.size() ||
        (e < curve.episodes.size() && curve.episodes[e].step <= curve.updates[u].step);
    if (take_episode) {
      const EpisodeRow& r = curve.episodes[e++];
      out += "episode," + std::to_string(r.step) + "," + std::to_string(r.seed) + "," +
             std::to_string(r.steps) + "," + (r.off_track ? "1" : "0") + "," +
             G(r.total_reward) + ",,,,," + G(r.epsilon) + "\n";
    } else {
      const UpdateRow& r = curve.updates[u++];
      out += "update," + std::to_string(r.step) + ",,,,," + std::to_string(r.updates) + "," +
             G(r.loss) + "," + G(r.mean_q) + "," + G(r.grad_norm) + "," + G(r.epsilon) + "\n";
    }
  }
  return out;
}

}  // namespace ra::dqn
