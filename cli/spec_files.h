// Loading reward spec files for the subcommands: compile, and on failure print
// compiler-style `FILE:LINE:COL: error: message` lines that editors and CI understand.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "common/error.h"
#include "reward/compiled_reward.h"

namespace ra::cli {

struct LoadedSpec {
  std::string path;
  std::string name;  // file stem: "reward/specs/paper_r3.rwd" -> "paper_r3"
  std::shared_ptr<const reward::CompiledReward> reward;
};

// The file stem used as a candidate's name ("-" gives "stdin").
std::string SpecName(const std::string& path);

// "FILE:LINE:COL: error: message" (LINE:COL omitted when the error has no position).
std::string FormatSpecError(const std::string& path, const Error& error);

// Reads and compiles one file; prints the error line to stderr and returns it on failure.
Result<LoadedSpec> LoadSpec(const std::string& path);

// Loads every file; prints every failure (not only the first) and fails if any failed.
Result<std::vector<LoadedSpec>> LoadSpecs(const std::vector<std::string>& paths);

}  // namespace ra::cli
