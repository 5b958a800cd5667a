#include "cli/env_options.h"

#include "cli/cli_io.h"

namespace ra::cli {

void EnvOptions::Add(CLI::App& sub) {
  sub.add_option("--env", env_file, "Environment config JSON (fields of docs/environment.md)");
  sub.add_option("--speed", speed, "Longitudinal speed, m/s");
  sub.add_option("--max-steps", max_steps, "Episode step limit");
}

Result<sim::EnvConfig> EnvOptions::Resolve() const {
  sim::EnvConfig config;
  if (!env_file.empty()) {
    RA_ASSIGN_OR_RETURN(auto text, ReadInput(env_file));
    const auto j = nlohmann::json::parse(text, nullptr, /*allow_exceptions=*/false);
    if (j.is_discarded()) {
      return MakeError(ErrorKind::kParse, "bad_json", env_file + ": not valid JSON");
    }
    auto parsed = sim::EnvConfigFromJson(j);
    if (!parsed) return parsed;
    config = *parsed;
  }
  if (speed) config.speed = *speed;
  if (max_steps) config.max_steps = *max_steps;
  RA_TRY(config.Validate());
  return config;
}

}  // namespace ra::cli
