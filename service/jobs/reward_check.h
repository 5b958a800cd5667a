// Compiling and auditing a reward spec for the API: validate (CI lint), create, and the
// inline rewards of a job all go through here, so they accept and reject the same specs.
#pragma once

#include <memory>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "common/error.h"
#include "reward/compiled_reward.h"
#include "sim/env_config.h"

namespace ra::service {

struct CheckedReward {
  std::shared_ptr<const reward::CompiledReward> compiled;
  nlohmann::json params;       // overrides as given, normalised to an object
  nlohmann::json description;  // {"params":[…], "variables":[…], "audit":{…}, …}
};

// `params` may be null (no overrides). `field` names the spec in errors ("rewards[0]";
// empty at top level). DSL errors come back as kParse "dsl_error" with line/col; bad
// overrides as kInvalidArgument naming "params.<name>".
Result<CheckedReward> CheckReward(std::string_view source, const nlohmann::json* params,
                                  const sim::EnvConfig& env, std::string_view field = "");

// Compiles a stored or normalised reward entry {name, source, params} (already checked
// once; failures here are internal).
Result<std::shared_ptr<const reward::CompiledReward>> CompileEntry(const nlohmann::json& entry);

// The entry of `config["rewards"]` named `name`, compiled (a task names the reward it
// runs); kInternal "bad_task" when the job has none of that name.
Result<std::shared_ptr<const reward::CompiledReward>> CompileNamedEntry(const nlohmann::json& config,
                                                                        const std::string& name);

}  // namespace ra::service
