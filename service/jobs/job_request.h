// Turning a POST /v1/jobs body into a normalised job: kind lookup, reward resolution
// (stored ids or inline specs, compiled to check them), `from_job` (train the winner of
// a finished rank job), the kind's own strict validation and the canonical config text
// whose hash is the result cache's key.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "common/error.h"
#include "service/jobs/job_kind.h"
#include "service/store/store.h"

namespace ra::service {

struct PreparedJob {
  const JobKind* kind = nullptr;
  nlohmann::json config;    // normalised config, "kind" included
  std::string config_text;  // canonical serialisation (sorted keys, shortest numbers)
  std::string config_hash;  // 16 hex digits of FNV-1a 64 over config_text
  std::vector<std::string> reward_ids;  // stored rewards used (block their deletion)
  bool force = false;       // run again even if an identical job succeeded
};

Result<PreparedJob> PrepareJob(const nlohmann::json& body, Store& store,
                               const JobKindRegistry& kinds, const JobLimits& limits);

std::string ConfigHash(std::string_view canonical);

}  // namespace ra::service
