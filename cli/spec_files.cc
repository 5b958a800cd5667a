#include "cli/spec_files.h"

#include <cstdio>
#include <filesystem>
#include <optional>

#include "cli/cli_io.h"

namespace ra::cli {

std::string SpecName(const std::string& path) {
  if (path == "-") return "stdin";
  return std::filesystem::path(path).stem().string();
}

std::string FormatSpecError(const std::string& path, const Error& error) {
  std::string out = path + ":";
  if (error.span.line > 0) {
    out += std::to_string(error.span.line) + ":" + std::to_string(error.span.col) + ":";
  }
  return out + " error: " + error.message;
}

Result<LoadedSpec> LoadSpec(const std::string& path) {
  auto text = ReadInput(path);
  if (!text) {
    std::fprintf(stderr, "%s\n", FormatSpecError(path, text.error()).c_str());
    return std::unexpected(text.error());
  }
  auto compiled = reward::Compile(*text);
  if (!compiled) {
    std::fprintf(stderr, "%s\n", FormatSpecError(path, compiled.error()).c_str());
    return std::unexpected(compiled.error());
  }
  return LoadedSpec{path, SpecName(path),
                    std::make_shared<const reward::CompiledReward>(std::move(*compiled))};
}

Result<std::vector<LoadedSpec>> LoadSpecs(const std::vector<std::string>& paths) {
  std::vector<LoadedSpec> out;
  std::optional<Error> first;
  for (const std::string& p : paths) {
    auto spec = LoadSpec(p);
    if (spec) {
      out.push_back(std::move(*spec));
    } else if (!first) {
      first = spec.error();
    }
  }
  if (first) return std::unexpected(*first);
  return out;
}

}  // namespace ra::cli
