// `rewardaudit gc --db DB [--max-age-days N] [--max-store-mb M] [--dry-run] [--vacuum]
// [--json]`: one retention pass (docs/operations.md, "Retention"), also while a server
// serves the store. Exit 0 when the pass ran (whether or not it deleted anything), 1
// when the store failed, 2 for bad flags or a store that cannot be named.
#include <cstdio>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "cli/command_registry.h"
#include "common/error.h"
#include "service/store/retention_gc.h"
#include "service/store/store.h"

namespace ra::cli {
namespace {

struct GcArgs {
  std::string db = "rewardaudit.db";
  double max_age_days = 0;
  std::int64_t max_store_mb = 0;
  bool dry_run = false;
  bool vacuum = false;
  bool json = false;
};

nlohmann::json ReportJson(const service::GcReport& r, bool dry_run) {
  nlohmann::json deleted = nlohmann::json::array();
  for (const auto& c : r.deleted) {
    deleted.push_back({{"id", c.id}, {"kind", c.kind}, {"finished_at", c.finished_at}, {"bytes", c.bytes}});
  }
  return {{"dry_run", dry_run},
          {"deleted", deleted},
          {"freed_bytes", r.freed_bytes},
          {"data_bytes_before", r.data_bytes_before},
          {"store_bytes_before", r.disk_bytes_before},
          {"store_bytes_after", r.disk_bytes_after}};
}

int Fail(const Error& e) {
  std::fprintf(stderr, "error: %s (%s)\n", e.message.c_str(), e.code.c_str());
  return e.kind == ErrorKind::kInvalidArgument ? kExitUsage : kExitFailure;
}

int RunGcCommand(const GcArgs& a) {
  const service::RetentionPolicy policy{.max_age_days = a.max_age_days, .max_store_mb = a.max_store_mb};
  if (policy.Off() && !a.vacuum) {
    std::fprintf(stderr, "error: give --max-age-days, --max-store-mb or --vacuum (nothing is deleted without a limit)\n");
    return kExitUsage;
  }
  auto store = service::OpenStore(a.db, 1);
  if (!store) return Fail(store.error());
  const service::GcOptions options{.policy = policy, .dry_run = a.dry_run, .rewrite = a.vacuum};
  auto report = service::RunGc(**store, options);
  if (!report) return Fail(report.error());
  if (a.json) {
    std::printf("%s\n", ReportJson(*report, a.dry_run).dump(2).c_str());
    return kExitOk;
  }
  for (const auto& c : report->deleted) {
    std::printf("%s %s %s finished %s, %lld bytes\n", a.dry_run ? "would delete" : "deleted", c.kind.c_str(),
                c.id.c_str(), c.finished_at.c_str(), static_cast<long long>(c.bytes));
  }
  std::printf("%s %zu jobs (%lld bytes); store %lld -> %lld bytes\n", a.dry_run ? "would delete" : "deleted",
              report->deleted.size(), static_cast<long long>(report->freed_bytes),
              static_cast<long long>(report->disk_bytes_before), static_cast<long long>(report->disk_bytes_after));
  return kExitOk;
}

CommandRegistrar gc_command("gc", [](CLI::App& app, CliContext& ctx) {
  auto args = std::make_shared<GcArgs>();
  CLI::App* sub = app.add_subcommand(
      "gc", "Delete finished jobs by age and store size, oldest first (never pinned ones, nor one a later job uses)");
  sub->add_option("--db", args->db, "Store: a SQLite file or postgresql://USER@HOST:PORT/DB")->capture_default_str();
  sub->add_option("--max-age-days", args->max_age_days, "Delete finished jobs older than this, days")
      ->check(CLI::Range(0.0, 36500.0));
  sub->add_option("--max-store-mb", args->max_store_mb,
                  "Then delete the oldest until what the jobs hold is under this, MiB")
      ->check(CLI::Range(std::int64_t{0}, std::int64_t{1} << 30));
  sub->add_flag("--dry-run", args->dry_run, "List what would be deleted; delete nothing");
  sub->add_flag("--vacuum", args->vacuum,
                "SQLite: rewrite a store made before incremental vacuum once (VACUUM) so its file can shrink");
  sub->add_flag("--json", args->json, "Print the report as JSON");
  sub->callback([args, &ctx] { ctx.exit_code = RunGcCommand(*args); });
});

}  // namespace
}  // namespace ra::cli
