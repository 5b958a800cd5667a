// Shared by the `mpc`, `rank --mpc` and `tune` commands: reading reward spec files into
// named, compiled candidates (smoothed for the MPC's reward objective).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "common/error.h"
#include "reward/compiled_reward.h"

namespace ra::cli {

struct NamedReward {
  std::string name;  // the file's stem ("r3" for specs/r3.rwd)
  std::string source;
  std::shared_ptr<const reward::CompiledReward> reward;
};

// Reads and compiles each file; errors name the file and the DSL's line:col.
Result<std::vector<NamedReward>> LoadRewards(const std::vector<std::string>& paths,
                                             double smooth_epsilon = 1e-3);

}  // namespace ra::cli
