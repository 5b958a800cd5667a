// Small helpers shared by the subcommands: reading files or stdin ("-"), terminal checks.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "common/error.h"

namespace ra::cli {

// Reads a whole file; "-" reads standard input.
Result<std::string> ReadInput(const std::string& path);

// Writes a whole file (truncating).
Status WriteFile(const std::string& path, const std::string& contents);

// An experiment's results.json and results.md into `dir` (created), the Markdown echoed
// on stdout; returns the exit code.
int WriteExperimentResults(const std::string& dir, const nlohmann::json& results, const std::string& markdown);

// True when stderr is a terminal (progress bars are drawn only then).
bool StderrIsTerminal();

// A one-line progress bar on stderr, redrawn in place: "[#####     ] 12/40  ETA 3s".
void DrawProgress(const std::string& label, double fraction, double eta_s);
void EndProgress();

}  // namespace ra::cli
