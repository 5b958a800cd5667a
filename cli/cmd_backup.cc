// `rewardaudit backup --db DB OUT`: a consistent copy of a store, also while a server
// serves it (docs/operations.md, "Backup and restore").
#include <cstdio>
#include <memory>
#include <string>

#include "cli/cli_io.h"
#include "cli/command_registry.h"
#include "common/error.h"
#include "service/ops/store_backup.h"
#include "service/store/store.h"

namespace ra::cli {
namespace {

struct BackupArgs {
  std::string db = "rewardaudit.db";
  std::string out;
  bool force = false;
};

int RunBackup(const BackupArgs& a) {
  service::ops::BackupOptions options{.force = a.force, .on_progress = {}};
  if (StderrIsTerminal()) {
    options.on_progress = [](int done, int total) {
      DrawProgress("backup", total > 0 ? static_cast<double>(done) / total : 1.0, -1);
    };
  }
  const auto done = service::ops::BackupStore(a.db, a.out, options);
  if (options.on_progress) EndProgress();
  if (!done) {
    // The code too: scripts tell a refusal (store_locked, store_exists, …) from a failure.
    std::fprintf(stderr, "error: %s (%s)\n", done.error().message.c_str(), done.error().code.c_str());
    const ErrorKind kind = done.error().kind;
    return kind == ErrorKind::kInvalidArgument || kind == ErrorKind::kConflict ? kExitUsage : kExitFailure;
  }
  std::printf("backed up %s to %s\n", service::RedactedStore(a.db).c_str(), a.out.c_str());
  return kExitOk;
}

CommandRegistrar backup_command("backup", [](CLI::App& app, CliContext& ctx) {
  auto args = std::make_shared<BackupArgs>();
  CLI::App* sub = app.add_subcommand(
      "backup", "Copy a store consistently, also while a server uses it (SQLite: a store file; PostgreSQL: pg_dump)");
  sub->add_option("--db", args->db, "Store to copy: a SQLite file or postgresql://USER@HOST:PORT/DB")
      ->capture_default_str();
  sub->add_option("out", args->out, "Backup file to write")->required();
  sub->add_flag("--force", args->force, "Replace an existing backup file");
  sub->callback([args, &ctx] { ctx.exit_code = RunBackup(*args); });
});

}  // namespace
}  // namespace ra::cli
