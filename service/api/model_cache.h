// Trained networks for POST /v1/models/{id}/act: loaded from their artifact once and kept
// (artifacts never change; a hit is checked to be still stored, since retention deletes
// them), at most kCapacity of them. {id} is the model artifact's id or
// the id of the train job that produced it.
#pragma once

#include <list>
#include <memory>
#include <mutex>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "common/error.h"
#include "service/store/artifact_store.h"

namespace ra::service {

class ModelCache {
 public:
  static constexpr std::size_t kCapacity = 16;
  explicit ModelCache(ArtifactStore& store);
  ~ModelCache();

  // {obs:[the network's input: frame_stack × (10 or 11) numbers]} → {q:[3], action, model_id}.
  Result<nlohmann::json> Act(std::string_view id, const nlohmann::json& body);

 private:
  struct Entry;
  Result<std::shared_ptr<const Entry>> Load(std::string_view id);

  ArtifactStore& store_;
  std::mutex mu_;
  std::list<std::shared_ptr<const Entry>> entries_;  // most recently used first
};

}  // namespace ra::service
