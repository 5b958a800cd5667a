// `rewardaudit restore BACKUP --db DB`: a backup put back into a store no server uses
// (docs/operations.md, "Backup and restore").
#include <cstdio>
#include <memory>
#include <string>

#include "cli/command_registry.h"
#include "common/error.h"
#include "service/ops/store_backup.h"
#include "service/store/store.h"

namespace ra::cli {
namespace {

struct RestoreArgs {
  std::string backup;
  std::string db = "rewardaudit.db";
  bool force = false;
};

int RunRestore(const RestoreArgs& a) {
  const auto done = service::ops::RestoreStore(a.backup, a.db, {.force = a.force});
  if (!done) {
    // The code too: scripts tell a refusal (store_locked, store_exists, …) from a failure.
    std::fprintf(stderr, "error: %s (%s)\n", done.error().message.c_str(), done.error().code.c_str());
    const ErrorKind kind = done.error().kind;
    return kind == ErrorKind::kInvalidArgument || kind == ErrorKind::kConflict ? kExitUsage : kExitFailure;
  }
  std::printf("restored %s into %s\n", a.backup.c_str(), service::RedactedStore(a.db).c_str());
  return kExitOk;
}

CommandRegistrar restore_command("restore", [](CLI::App& app, CliContext& ctx) {
  auto args = std::make_shared<RestoreArgs>();
  CLI::App* sub = app.add_subcommand(
      "restore", "Put a backup into a store; refuses a store a server uses, and an existing one without --force");
  sub->add_option("backup", args->backup, "Backup file written by `rewardaudit backup`")->required();
  sub->add_option("--db", args->db, "Store to restore into: a SQLite file or postgresql://USER@HOST:PORT/DB")
      ->capture_default_str();
  sub->add_flag("--force", args->force, "Replace the store's current contents");
  sub->callback([args, &ctx] { ctx.exit_code = RunRestore(*args); });
});

}  // namespace
}  // namespace ra::cli
