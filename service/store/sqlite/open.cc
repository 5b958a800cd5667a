// OpenSqliteStore: one writer and a few read-only connections to one WAL file, and the
// roles of this folder over them.
#include <algorithm>

#include "service/store/backend_roles.h"
#include "service/store/sqlite/migrations.h"
#include "service/store/sqlite/pool.h"

namespace ra::service {

Result<std::unique_ptr<Store>> OpenSqliteStore(const std::string& path, const SqliteOptions& options) {
  using sqlite::Connection;
  if (path.empty() || path == ":memory:") {
    return MakeError(ErrorKind::kInvalidArgument, "invalid_store_path", "the store needs a file path (not ':memory:')");
  }
  auto writer = Connection::Open(path, false, options.busy_timeout_ms);
  if (!writer) return std::unexpected(writer.error());
  // auto_vacuum first: it takes effect only on a file without tables (a new store); an
  // older store keeps its mode until `rewardaudit gc --vacuum` (docs/operations.md,
  // "Retention").
  RA_TRY((*writer)->Exec("PRAGMA auto_vacuum = INCREMENTAL;"));
  // WAL: readers never block the writer; NORMAL sync is crash-safe in WAL mode (a
  // power loss may drop the last commits, never corrupt the file).
  RA_TRY((*writer)->Exec("PRAGMA journal_mode = WAL; PRAGMA synchronous = NORMAL; PRAGMA foreign_keys = ON;"));
  auto version = sqlite::ApplyMigrations(**writer);
  if (!version) return std::unexpected(version.error());
  std::vector<std::unique_ptr<Connection>> readers;
  for (int i = 0; i < std::max(1, options.read_connections); ++i) {
    auto r = Connection::Open(path, false, options.busy_timeout_ms);
    if (!r) return std::unexpected(r.error());
    RA_TRY((*r)->Exec("PRAGMA query_only = 1;"));
    readers.push_back(std::move(*r));
  }
  auto pool = std::make_shared<sqlite::ConnectionPool>(std::move(*writer), std::move(readers));
  return ComposeRoles(std::move(pool), *version);
}

}  // namespace ra::service
