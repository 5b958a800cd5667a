// `rewardaudit migrate --from DB --to DB`: a store moved between backends (SQLite and
// PostgreSQL, either way), resumable, with per-table counts and checksums
// (docs/operations.md, "Moving to PostgreSQL").
#include <cstdio>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "cli/command_registry.h"
#include "common/error.h"
#include "service/ops/store_migrate.h"

namespace ra::cli {
namespace {

struct MigrateArgs {
  std::string from;
  std::string to;
  int batch = 500;
  bool upgrade_source = false;
  bool json = false;
  bool fault_injection = false;
  int fault_stop_after_batches = 0;
};

void PrintText(const service::ops::MigrateReport& r) {
  std::printf("%s %s into %s (schema version %d)\n", r.resumed ? "resumed; copied" : "copied", r.from.c_str(),
              r.to.c_str(), r.schema_version);
  std::printf("%-12s %10s %10s  %-16s %-16s %s\n", "table", "source", "dest", "source sha256", "dest sha256", "check");
  for (const auto& t : r.tables) {
    std::printf("%-12s %10lld %10lld  %-16.16s %-16.16s %s\n", t.table.c_str(), static_cast<long long>(t.source_rows),
                static_cast<long long>(t.destination_rows), t.copied ? t.source_sha256.c_str() : "-",
                t.copied ? t.destination_sha256.c_str() : "-",
                !t.copied ? "not copied (live state)" : t.Matches() ? "ok" : "MISMATCH");
  }
  std::printf("%s\n", r.ok ? "check: ok" : "check: FAILED (the destination keeps its progress; see the rows above)");
}

void PrintJson(const service::ops::MigrateReport& r) {
  nlohmann::json tables = nlohmann::json::array();
  for (const auto& t : r.tables) {
    tables.push_back({{"table", t.table},
                      {"copied", t.copied},
                      {"source_rows", t.source_rows},
                      {"destination_rows", t.destination_rows},
                      {"source_sha256", t.source_sha256},
                      {"destination_sha256", t.destination_sha256},
                      {"match", t.Matches()}});
  }
  const nlohmann::json out = {{"from", r.from},     {"to", r.to},         {"schema_version", r.schema_version},
                              {"resumed", r.resumed}, {"tables", tables}, {"ok", r.ok}};
  std::printf("%s\n", out.dump(2).c_str());
}

int RunMigrate(const MigrateArgs& a) {
  if (a.fault_stop_after_batches > 0 && !a.fault_injection) {
    std::fprintf(stderr, "error: --fault-stop-after-batches needs --fault-injection\n");
    return kExitUsage;
  }
  const service::ops::MigrateOptions options{.batch = a.batch,
                                             .upgrade_source = a.upgrade_source,
                                             .fault_stop_after_batches = a.fault_stop_after_batches};
  const auto report = service::ops::MigrateStore(a.from, a.to, options);
  if (!report) {
    // The code too: scripts tell a refusal (store_locked, destination_not_empty, …) from a failure.
    std::fprintf(stderr, "error: %s (%s)\n", report.error().message.c_str(), report.error().code.c_str());
    const ErrorKind kind = report.error().kind;
    return kind == ErrorKind::kInvalidArgument || kind == ErrorKind::kConflict ? kExitUsage : kExitFailure;
  }
  if (a.json) {
    PrintJson(*report);
  } else {
    PrintText(*report);
  }
  return report->ok ? kExitOk : kExitFailure;
}

CommandRegistrar migrate_command("migrate", [](CLI::App& app, CliContext& ctx) {
  auto args = std::make_shared<MigrateArgs>();
  CLI::App* sub = app.add_subcommand(
      "migrate", "Copy a whole store into a new one, SQLite or PostgreSQL either side, resumably, and check both agree");
  sub->add_option("--from", args->from, "Store to copy: a SQLite file or postgresql://USER@HOST:PORT/DB")->required();
  sub->add_option("--to", args->to, "New store to fill (created and migrated to this build's schema)")->required();
  sub->add_option("--batch", args->batch, "Rows per destination transaction")->capture_default_str()->check(
      CLI::Range(1, 1000000));
  sub->add_flag("--upgrade-source", args->upgrade_source,
                "Migrate an older source to this build's schema first (this writes to the source: back it up)");
  sub->add_flag("--json", args->json, "Print the per-table report as JSON");
  sub->add_flag("--fault-injection", args->fault_injection, "Enable the test-only fault flags below");
  sub->add_option("--fault-stop-after-batches", args->fault_stop_after_batches,
                  "Test only: stop (exit 1, fault_stop) after this many committed batches, as a kill would")
      ->check(CLI::NonNegativeNumber);
  sub->callback([args, &ctx] { ctx.exit_code = RunMigrate(*args); });
});

}  // namespace
}  // namespace ra::cli
