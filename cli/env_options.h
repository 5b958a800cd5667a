// The environment flags shared by every subcommand: --env FILE.json, --speed, --max-steps.
#pragma once

#include <optional>
#include <string>

#include <CLI/CLI.hpp>

#include "common/error.h"
#include "sim/env_config.h"

namespace ra::cli {

struct EnvOptions {
  std::string env_file;
  std::optional<double> speed;
  std::optional<int> max_steps;

  void Add(CLI::App& sub);
  // Defaults, then the JSON file, then the flags; validated.
  Result<sim::EnvConfig> Resolve() const;
};

}  // namespace ra::cli
