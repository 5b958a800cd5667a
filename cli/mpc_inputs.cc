#include "cli/mpc_inputs.h"

#include <filesystem>

#include "cli/cli_io.h"

namespace ra::cli {

Result<std::vector<NamedReward>> LoadRewards(const std::vector<std::string>& paths,
                                             double smooth_epsilon) {
  std::vector<NamedReward> out;
  for (const std::string& path : paths) {
    RA_ASSIGN_OR_RETURN(auto text, ReadInput(path));
    auto compiled = reward::Compile(text, {}, {.smooth_epsilon = smooth_epsilon});
    if (!compiled) {
      Error e = compiled.error();
      e.message = path + ":" + std::to_string(e.span.line) + ":" + std::to_string(e.span.col) +
                  ": " + e.message;
      return std::unexpected(e);
    }
    const std::string stem = path == "-" ? "stdin" : std::filesystem::path(path).stem().string();
    out.push_back({stem, text, std::make_shared<const reward::CompiledReward>(std::move(*compiled))});
  }
  return out;
}

}  // namespace ra::cli
