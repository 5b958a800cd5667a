// `rewardaudit experiment predictive-validity` (docs/learnability.md, "The
// predictive-validity study"): added to `experiment` by cmd_experiment.cc's registrar.
#pragma once

#include <CLI/CLI.hpp>

#include "cli/command_registry.h"

namespace ra::cli {

void AddPredictiveValidity(CLI::App& experiment, CliContext& ctx);

}  // namespace ra::cli
