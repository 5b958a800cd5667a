#include "service/api/model_cache.h"

#include <cmath>

#include <vector>

#include "dqn/checkpoint.h"
#include "dqn/dqn_policy.h"

namespace ra::service {

struct ModelCache::Entry {
  std::string artifact_id;
  std::string job_id;
  dqn::Checkpoint checkpoint;
};

ModelCache::ModelCache(ArtifactStore& store) : store_(store) {}
ModelCache::~ModelCache() = default;

Result<std::shared_ptr<const ModelCache::Entry>> ModelCache::Load(std::string_view id) {
  std::shared_ptr<const Entry> hit;
  {
    std::lock_guard lock(mu_);
    for (auto it = entries_.begin(); it != entries_.end(); ++it) {
      if ((*it)->artifact_id == id || (*it)->job_id == id) {
        hit = *it;
        entries_.erase(it);
        break;
      }
    }
  }
  if (hit) {
    // Its job may have been deleted since (retention): the artifact's row says so.
    auto still = store_.GetArtifactInfo(hit->artifact_id);
    if (!still) return std::unexpected(still.error());
    std::lock_guard lock(mu_);
    entries_.push_front(hit);
    return hit;
  }
  std::string artifact_id(id);
  if (id.starts_with("job_")) {
    RA_ASSIGN_OR_RETURN(auto list, store_.ListArtifacts(id));
    artifact_id.clear();
    for (const auto& a : list) {
      if (a.kind == "model") artifact_id = a.id;
    }
    if (artifact_id.empty()) {
      return MakeError(ErrorKind::kNotFound, "not_found", "job '" + std::string(id) + "' has no trained model");
    }
  }
  RA_ASSIGN_OR_RETURN(auto art, store_.GetArtifact(artifact_id));
  if (art.kind != "model") {
    return MakeError(ErrorKind::kNotFound, "not_found", "artifact '" + artifact_id + "' is not a model");
  }
  RA_ASSIGN_OR_RETURN(auto checkpoint, dqn::ParseCheckpoint(art.data));
  auto entry = std::make_shared<Entry>(Entry{art.id, art.job_id, std::move(checkpoint)});
  std::lock_guard lock(mu_);
  entries_.push_front(entry);
  if (entries_.size() > kCapacity) entries_.pop_back();
  return std::shared_ptr<const Entry>(entry);
}

Result<nlohmann::json> ModelCache::Act(std::string_view id, const nlohmann::json& body) {
  if (!body.is_object()) return FieldError("(body)", "must be a JSON object {obs:[the model's input numbers: frame_stack frames of 10, or 11 with observe_steering]}");
  for (const auto& [key, _] : body.items()) {
    if (key != "obs") return FieldError(key, "unknown key");
  }
  if (!body.contains("obs") || !body["obs"].is_array()) return FieldError("obs", "is required: an array of the model's input numbers (10, 11 with observe_steering, times frame_stack)");
  std::vector<double> obs;
  // Observations are angles (rad) and offsets (m): |x| ≤ 1e6 is far beyond any state,
  // and keeps the network's float arithmetic finite (1e308 answered q: [null, null, null]).
  constexpr double kMaxInput = 1e6;
  for (std::size_t i = 0; i < body["obs"].size(); ++i) {
    const auto& v = body["obs"][i];
    const std::string field = "obs[" + std::to_string(i) + "]";
    if (!v.is_number()) return FieldError(field, "must be a number");
    const double x = v.get<double>();
    if (!(std::abs(x) <= kMaxInput)) return FieldError(field, "must be a finite number with |x| <= 1e6");
    obs.push_back(x);
  }
  RA_ASSIGN_OR_RETURN(auto entry, Load(id));
  auto act = dqn::Act(entry->checkpoint.network, obs);
  if (!act) {
    Error e = act.error();
    e.field = "obs";
    return std::unexpected(std::move(e));
  }
  for (double q : act->q) {
    if (!std::isfinite(q)) return FieldError("obs", "the network's Q-values are not finite for this input");
  }
  nlohmann::json out = dqn::ToJson(*act);
  out["model_id"] = entry->artifact_id;
  return out;
}

}  // namespace ra::service
