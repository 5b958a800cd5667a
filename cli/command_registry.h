// Each subcommand lives in its own cmd_<name>.cc and registers itself here at static
// initialisation, so main.cc never lists commands.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

namespace ra::cli {

// Exit codes CI scripts can test.
inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;  // the work ran and found a problem, or failed
inline constexpr int kExitUsage = 2;    // bad flags, unreadable input, invalid config

struct CliContext {
  int exit_code = kExitOk;
};

// `setup` adds the subcommand to `app` and installs its callback; the callback stores
// its exit code in the context.
using CommandSetup = std::function<void(CLI::App& app, CliContext& ctx)>;

struct CommandEntry {
  std::string name;
  CommandSetup setup;
};

std::vector<CommandEntry>& CommandRegistry();

// A command file registers with a namespace-scope `CommandRegistrar NAME_command(...)`,
// named after its command: in a unity build several command files share one translation
// unit (docs/build.md).
struct CommandRegistrar {
  CommandRegistrar(std::string name, CommandSetup setup) {
    CommandRegistry().push_back({std::move(name), std::move(setup)});
  }
};

}  // namespace ra::cli
