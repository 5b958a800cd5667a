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
  return {{"episodes", std::move(episodes)}, {"updates", std::move(updates)}};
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
