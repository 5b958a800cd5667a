// `rewardaudit gate CANDIDATE.rwd --baseline BASE.rwd`: the CI gate for a changed reward
// (gate/gate.h). Exit 0 when every rule passes, 1 when one fails, 2 for usage errors, an
// unreadable or invalid spec, or bad rules; --junit writes the report CI systems display.
#include <cstdio>
#include <memory>
#include <optional>
#include <string>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "cli/cli_io.h"
#include "cli/command_registry.h"
#include "cli/env_options.h"
#include "cli/progress_bar.h"
#include "cli/spec_files.h"
#include "gate/gate.h"
#include "gate/junit.h"

namespace ra::cli {
namespace {

struct GateArgs {
  std::string candidate;
  std::string baseline;
  std::string rules_file;
  std::string junit;
  int tracks = gate::kDefaultGateTracks;
  std::uint64_t seed = 0;
  std::optional<int> iterations;
  std::optional<int> depth;
  int threads = 0;
  EnvOptions env;
  bool json = false;
};

int Usage(const std::string& message) {
  std::fprintf(stderr, "error: %s\n", message.c_str());
  return kExitUsage;
}

Result<gate::Rules> ReadRules(const std::string& path) {
  if (path.empty()) return gate::RulesFromJson(nullptr);
  RA_ASSIGN_OR_RETURN(auto text, ReadInput(path));
  const auto j = nlohmann::json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded()) return MakeError(ErrorKind::kParse, "bad_json", path + ": not valid JSON");
  return gate::RulesFromJson(j);
}

void PrintVerdict(const gate::GateReport& r) {
  std::printf("%s", fmt::format("gate: {} (candidate) vs {} (baseline), {} tracks from seed {}\n", r.candidate,
                                r.baseline, r.config.rank.tracks, r.config.rank.seed0)
                        .c_str());
  for (const auto* s : {&r.measured.candidate, &r.measured.baseline}) {
    if (s->episodes == 0) continue;  // not ranked: equivalent_passes certified the candidate
    std::printf("%s", fmt::format("  {:<18} mean steps {:8.1f} [{:.1f}, {:.1f}]  success {:5.1f}%  mean|d| {:.4f}\n",
                                  s->name.substr(0, 18), s->mean_steps, s->ci95.lo, s->ci95.hi,
                                  100 * s->success_rate, s->mean_abs_d)
                          .c_str());
  }
  for (const auto& o : r.verdict.rules) std::printf("  %s  %s\n", o.passed ? "PASS" : "FAIL", o.message.c_str());
  std::printf("%s", fmt::format("verdict: {} ({} of {} rules failed), {:.1f} s\n", r.verdict.pass ? "PASS" : "FAIL",
                                r.verdict.reasons.size(), r.verdict.rules.size(), r.wall_s)
                        .c_str());
}

int RunGateCommand(const GateArgs& a) {
  auto env = a.env.Resolve();
  if (!env) return Usage(Describe(env.error()));
  auto rules = ReadRules(a.rules_file);
  if (!rules) return Usage((a.rules_file.empty() ? "" : a.rules_file + ": ") + Describe(rules.error()));
  gate::GateConfig config{.rules = *rules};
  config.rank.env = *env;
  config.rank.tracks = a.tracks;
  config.rank.seed0 = a.seed;
  config.rank.threads = a.threads;
  config.rank.references = false;
  if (a.iterations) config.rank.mcts.iterations = *a.iterations;
  if (a.depth) config.rank.mcts.depth = *a.depth;
  if (auto v = config.rank.Validate(); !v) return Usage(Describe(v.error()));
  if (a.tracks < 2) return Usage("--tracks: a gate needs at least 2 tracks for its paired test");
  auto candidate = LoadSpec(a.candidate);
  auto baseline = LoadSpec(a.baseline);
  if (!candidate || !baseline) return kExitUsage;  // LoadSpec printed FILE:LINE:COL

  ProgressBar bar("gate");
  RunControl control;
  if (!a.json) control.on_progress = bar.Callback();
  auto report = gate::RunGate({candidate->name, candidate->reward}, {baseline->name, baseline->reward}, config, control);
  if (!report) {
    std::fprintf(stderr, "error: %s\n", Describe(report.error()).c_str());
    return report.error().kind == ErrorKind::kInvalidArgument ? kExitUsage : kExitFailure;
  }
  if (!a.junit.empty()) {
    const std::string xml = gate::JUnitXml(report->verdict, {report->candidate, report->baseline, report->wall_s});
    if (auto w = WriteFile(a.junit, xml); !w) {
      std::fprintf(stderr, "error: %s\n", Describe(w.error()).c_str());
      return kExitUsage;
    }
  }
  if (a.json) {
    std::printf("%s\n", gate::ToJson(*report).dump(2).c_str());
  } else {
    PrintVerdict(*report);
  }
  return report->verdict.pass ? kExitOk : kExitFailure;
}

CommandRegistrar gate_command("gate", [](CLI::App& app, CliContext& ctx) {
  auto a = std::make_shared<GateArgs>();
  CLI::App* sub = app.add_subcommand("gate", "CI gate: pass/fail of a candidate reward against a baseline");
  sub->add_option("candidate", a->candidate, "The changed reward spec (.rwd)")->required();
  sub->add_option("--baseline", a->baseline, "The reward it replaces (.rwd)")->required();
  sub->add_option("--rules", a->rules_file, "Rules JSON (default {\"not_worse\": {\"level\": 0.95}})");
  sub->add_option("--tracks", a->tracks, "Evaluation tracks N (default 20)");
  sub->add_option("--seed", a->seed, "First evaluation track seed s0");
  sub->add_option("--iterations", a->iterations, "MCTS iterations per decision K");
  sub->add_option("--depth", a->depth, "Rollout depth H");
  sub->add_option("--threads", a->threads, "Worker threads (0 = all cores)");
  a->env.Add(*sub);
  sub->add_option("--junit", a->junit, "Write a JUnit XML report here (one testcase per rule)");
  sub->add_flag("--json", a->json, "Machine-readable output");
  sub->callback([a, &ctx] { ctx.exit_code = RunGateCommand(*a); });
});

}  // namespace
}  // namespace ra::cli
