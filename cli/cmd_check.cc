// `rewardaudit check FILE...`: validate reward specs without running anything (for CI
// and editors). Prints `FILE: ok` or compiler-style `FILE:LINE:COL: error: message
// [code]`; exit 0 if all are valid, 1 if any is not, 2 on usage errors or unreadable
// files. `--json` prints [{file, ok, errors: [{code, message, line, col}],
// params: [{name, value, lo, hi}]}] (lo/hi null when a parameter has no range).
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli/cli_io.h"
#include "cli/command_registry.h"
#include "cli/param_overrides.h"
#include "reward/compiled_reward.h"

namespace ra::cli {
namespace {

struct CheckArgs {
  std::vector<std::string> files;
  std::vector<std::string> params;  // NAME=VALUE overrides
  bool json = false;
};

std::string Label(const std::string& path) { return path == "-" ? "<stdin>" : path; }

nlohmann::json Bound(double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(); }

nlohmann::json ErrorJson(const Error& e) {
  return {{"code", e.code}, {"message", e.message}, {"line", e.span.line}, {"col", e.span.col}};
}

void PrintError(const std::string& label, const Error& e) {
  if (e.span.line > 0) {
    std::printf("%s:%d:%d: error: %s [%s]\n", label.c_str(), e.span.line, e.span.col,
                e.message.c_str(), e.code.c_str());
  } else {
    std::printf("%s: error: %s [%s]\n", label.c_str(), e.message.c_str(), e.code.c_str());
  }
}

int RunCheck(const CheckArgs& args) {
  auto overrides = ParseParamOverrides(args.params);
  if (!overrides) {
    std::fprintf(stderr, "error: %s\n", overrides.error().message.c_str());
    return kExitUsage;
  }
  int exit_code = kExitOk;
  nlohmann::json report = nlohmann::json::array();
  for (const std::string& path : args.files) {
    const std::string label = Label(path);
    nlohmann::json entry = {{"file", label}, {"ok", false}, {"errors", nlohmann::json::array()},
                            {"params", nlohmann::json::array()}};
    auto text = ReadInput(path);
    if (!text) {
      std::fprintf(stderr, "%s: error: %s\n", label.c_str(), text.error().message.c_str());
      entry["errors"].push_back(ErrorJson(text.error()));
      report.push_back(entry);
      exit_code = kExitUsage;
      continue;
    }
    auto compiled = reward::Compile(*text, *overrides);
    if (!compiled) {
      if (!args.json) PrintError(label, compiled.error());
      entry["errors"].push_back(ErrorJson(compiled.error()));
      if (exit_code == kExitOk) exit_code = kExitFailure;
    } else {
      if (!args.json) std::printf("%s: ok\n", label.c_str());
      entry["ok"] = true;
      for (const reward::ParamInfo& p : compiled->Params()) {
        entry["params"].push_back(
            {{"name", p.name}, {"value", p.value}, {"lo", Bound(p.lo)}, {"hi", Bound(p.hi)}});
      }
    }
    report.push_back(entry);
  }
  if (args.json) std::printf("%s\n", report.dump(2).c_str());
  return exit_code;
}

CommandRegistrar check_command("check", [](CLI::App& app, CliContext& ctx) {
  auto args = std::make_shared<CheckArgs>();
  auto* sub = app.add_subcommand("check", "Validate reward spec files (FILE '-' reads stdin)");
  sub->add_option("files", args->files, "Reward spec files (.rwd)")->required();
  sub->add_option("--param", args->params, "Override a parameter: NAME=VALUE (repeatable)")
      ->allow_extra_args(false);  // one value per --param, so FILE is not swallowed
  sub->add_flag("--json", args->json, "Print a JSON report");
  sub->callback([args, &ctx] { ctx.exit_code = RunCheck(*args); });
});

}  // namespace
}  // namespace ra::cli
