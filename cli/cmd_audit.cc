// `rewardaudit audit FILE`: the static audit of one reward spec (docs/dsl.md): its range over
// the environment's state box by interval arithmetic, the variables it depends on, and
// warnings with stable codes, printed as `FILE:LINE:COL: warning: message [code]`.
// Exit 0 when the spec compiles (1 with --werror if there are warnings), 1 when it does
// not, 2 on usage errors or an unreadable file. `--json` prints one object.
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli/cli_io.h"
#include "cli/command_registry.h"
#include "cli/param_overrides.h"
#include "reward/audit.h"
#include "reward/compiled_reward.h"
#include "reward/diagnostic.h"

namespace ra::cli {
namespace {

struct AuditArgs {
  std::string file;
  std::vector<std::string> params;  // NAME=VALUE overrides
  reward::AuditBox box;
  bool json = false;
  bool werror = false;
};

nlohmann::json Num(double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(); }
nlohmann::json RangeJson(const reward::Interval& r) { return {{"lo", Num(r.lo)}, {"hi", Num(r.hi)}}; }

std::string RangeText(const reward::Interval& r) {
  std::string out = "[";
  out += reward::FormatShort(r.lo);
  out += ", ";
  out += reward::FormatShort(r.hi);
  out += "]";
  return out;
}

std::vector<std::string> VarList(reward::VarMask mask) {
  std::vector<std::string> out;
  for (int i = 0; i < reward::kNumVars; ++i) {
    if (mask & reward::VarBit(static_cast<reward::Var>(i))) {
      out.emplace_back(reward::kVarNames[static_cast<std::size_t>(i)]);
    }
  }
  return out;
}

std::string Join(const std::vector<std::string>& items) {
  if (items.empty()) return "(none: constant)";
  std::string out;
  for (const auto& s : items) out += (out.empty() ? "" : ", ") + s;
  return out;
}

nlohmann::json BoxJson(const reward::AuditBox& b) {
  return {{"v", b.v},   {"lf", b.lf}, {"lr", b.lr}, {"dt", b.dt}, {"delta_max", b.delta_max},
          {"ddelta_max", b.ddelta_max}, {"kappa_max", b.kappa_max}, {"w", b.w},
          {"max_steps", b.max_steps}};
}

void PrintText(const std::string& label, const reward::AuditReport& r, const reward::AuditBox& b) {
  std::printf("%s: reward in %s\n", label.c_str(), RangeText(r.range).c_str());
  std::printf("  in lane:     %s\n", RangeText(r.in_lane).c_str());
  std::printf("  off track:   %s\n", RangeText(r.off_track).c_str());
  std::printf("  depends on:  %s\n", Join(VarList(r.depends_on)).c_str());
  std::printf("  in lane on:  %s\n", Join(VarList(r.in_lane_depends_on)).c_str());
  std::printf("  state box:   v=%s m/s, w=%s m, dt=%s s, delta_max=%s rad, kappa_max=%s 1/m, "
              "max_steps=%d\n",
              reward::FormatNumber(b.v).c_str(), reward::FormatNumber(b.w).c_str(),
              reward::FormatNumber(b.dt).c_str(), reward::FormatNumber(b.delta_max).c_str(),
              reward::FormatShort(b.kappa_max).c_str(), b.max_steps);
  for (const auto& w : r.warnings) {
    std::printf("%s:%d:%d: warning: %s [%s]\n", label.c_str(), w.span.line, w.span.col,
                w.message.c_str(), w.code.c_str());
  }
  std::printf("%zu warning%s\n", r.warnings.size(), r.warnings.size() == 1 ? "" : "s");
}

int RunAudit(const AuditArgs& args) {
  const std::string label = args.file == "-" ? "<stdin>" : args.file;
  auto overrides = ParseParamOverrides(args.params);
  if (!overrides) {
    std::fprintf(stderr, "error: %s\n", overrides.error().message.c_str());
    return kExitUsage;
  }
  auto text = ReadInput(args.file);
  if (!text) {
    std::fprintf(stderr, "%s: error: %s\n", label.c_str(), text.error().message.c_str());
    return kExitUsage;
  }
  nlohmann::json j = {{"file", label}, {"ok", false}, {"errors", nlohmann::json::array()}};
  auto compiled = reward::Compile(*text, *overrides);
  if (!compiled) {
    const Error& e = compiled.error();
    j["errors"].push_back({{"code", e.code}, {"message", e.message}, {"line", e.span.line},
                           {"col", e.span.col}});
    if (args.json) {
      std::printf("%s\n", j.dump(2).c_str());
    } else {
      std::printf("%s:%d:%d: error: %s [%s]\n", label.c_str(), e.span.line, e.span.col,
                  e.message.c_str(), e.code.c_str());
    }
    return kExitFailure;
  }
  auto report = reward::Audit(*compiled, args.box);
  if (!report) {
    std::fprintf(stderr, "error: %s\n", report.error().message.c_str());
    return kExitUsage;
  }
  if (args.json) {
    j["ok"] = true;
    j["range"] = RangeJson(report->range);
    j["in_lane"] = RangeJson(report->in_lane);
    j["off_track"] = RangeJson(report->off_track);
    j["depends_on"] = VarList(report->depends_on);
    j["in_lane_depends_on"] = VarList(report->in_lane_depends_on);
    j["warnings"] = nlohmann::json::array();
    for (const auto& w : report->warnings) {
      j["warnings"].push_back({{"code", w.code}, {"message", w.message}, {"line", w.span.line},
                               {"col", w.span.col}});
    }
    j["params"] = nlohmann::json::array();
    for (const auto& p : compiled->Params()) {
      j["params"].push_back({{"name", p.name}, {"value", p.value}, {"lo", Num(p.lo)}, {"hi", Num(p.hi)}});
    }
    j["box"] = BoxJson(args.box);
    std::printf("%s\n", j.dump(2).c_str());
  } else {
    PrintText(label, *report, args.box);
  }
  return (args.werror && !report->warnings.empty()) ? kExitFailure : kExitOk;
}

CommandRegistrar audit_command("audit", [](CLI::App& app, CliContext& ctx) {
  auto args = std::make_shared<AuditArgs>();
  auto* sub = app.add_subcommand("audit", "Static audit of a reward spec: range, dependencies, warnings");
  sub->add_option("file", args->file, "Reward spec file (.rwd); '-' reads stdin")->required();
  sub->add_option("--param", args->params, "Override a parameter: NAME=VALUE (repeatable)")
      ->allow_extra_args(false);  // one value per --param, so FILE is not swallowed
  sub->add_flag("--json", args->json, "Print a JSON report");
  sub->add_flag("--werror", args->werror, "Exit 1 when there are warnings");
  sub->add_option("--v", args->box.v, "Speed, m/s")->capture_default_str();
  sub->add_option("--w", args->box.w, "Lane half-width, m")->capture_default_str();
  sub->add_option("--dt", args->box.dt, "Step, s")->capture_default_str();
  sub->add_option("--lf", args->box.lf, "Front axle to centre of mass, m")->capture_default_str();
  sub->add_option("--lr", args->box.lr, "Rear axle to centre of mass, m")->capture_default_str();
  sub->add_option("--delta-max", args->box.delta_max, "Steering limit, rad")->capture_default_str();
  sub->add_option("--kappa-max", args->box.kappa_max, "Largest curvature, 1/m")->capture_default_str();
  sub->add_option("--max-steps", args->box.max_steps, "Episode cap, steps")->capture_default_str();
  sub->callback([args, &ctx] { ctx.exit_code = RunAudit(*args); });
});

}  // namespace
}  // namespace ra::cli
