#include "service/ops/store_migrate.h"

#include <algorithm>
#include <filesystem>
#include <memory>
#include <optional>

#include <nlohmann/json.hpp>

#include "service/ops/migrate_checksum.h"
#include "service/ops/migrate_table.h"
#include "service/server_lock.h"
#include "service/store/migrations.h"
#include "service/store/store.h"

namespace ra::service::ops {
namespace {

using Json = nlohmann::json;

// A SQLite side's server lock, held for the whole run: no server starts on a store that is
// being read or filled (docs/service.md, "One server per store").
Result<std::unique_ptr<ServerLock>> LockSqlite(const std::string& db, const std::string& side) {
  if (const auto pid = ServerLock::Holder(db)) {
    return MakeError(ErrorKind::kConflict, "store_locked",
                     "a rewardaudit server (pid " + *pid + ") is using the " + side + " " + db + "; stop it first");
  }
  auto lock = ServerLock::Acquire(db);
  if (!lock && lock.error().code == "store_locked") {
    Error e = lock.error();
    e.kind = ErrorKind::kConflict;
    return std::unexpected(e);
  }
  return lock;
}

struct Side {
  std::unique_ptr<ServerLock> lock;  // SQLite only
  std::unique_ptr<StoreEndpoint> store;
};

Result<Side> OpenSide(const std::string& db, bool destination) {
  Side side;
  const std::string role = destination ? "destination" : "source";
  if (IsPostgresUrl(db)) {
    RA_ASSIGN_OR_RETURN(side.store, OpenPostgresEndpoint(db));
    RA_ASSIGN_OR_RETURN(const int others, side.store->OtherSessions());
    if (others > 0) {
      return MakeError(ErrorKind::kConflict, "store_locked",
                       std::to_string(others) + " other session(s) are connected to the " + role + " " +
                           RedactedStore(db) + " (a server or worker?); stop them first");
    }
    return side;
  }
  std::error_code ec;
  if (!destination && !std::filesystem::exists(db, ec)) {
    return MakeError(ErrorKind::kInvalidArgument, "store_missing", "no store at " + db);
  }
  RA_ASSIGN_OR_RETURN(side.lock, LockSqlite(db, role));
  RA_ASSIGN_OR_RETURN(side.store, OpenSqliteEndpoint(db, destination));
  return side;
}

// The source as the destination's progress names it: an absolute path, or the redacted URL.
std::string SourceIdentity(const std::string& from) {
  if (IsPostgresUrl(from)) return RedactedStore(from);
  std::error_code ec;
  const auto abs = std::filesystem::absolute(from, ec);
  return ec ? from : abs.lexically_normal().string();
}

Status CheckSourceVersion(StoreEndpoint& src, const MigrateOptions& options) {
  RA_ASSIGN_OR_RETURN(const int version, src.SchemaVersion());
  if (version == 0) {
    return MakeError(ErrorKind::kInvalidArgument, "not_a_store", src.Name() + " holds no rewardaudit schema");
  }
  if (version > LatestSchemaVersion()) {
    Error e = CheckNotTooNew(version).error();
    e.kind = ErrorKind::kInvalidArgument;
    return std::unexpected(e);
  }
  if (version == LatestSchemaVersion()) return {};
  if (!options.upgrade_source) {
    return MakeError(ErrorKind::kInvalidArgument, "source_outdated",
                     "the source " + src.Name() + " has schema version " + std::to_string(version) +
                         " and this build writes version " + std::to_string(LatestSchemaVersion()) +
                         ": back it up, then pass --upgrade-source to migrate it first (or start this build's "
                         "server on it once)");
  }
  return src.Upgrade();
}

// The columns both sides hold must be the same names with the same types; the
// destination's order is the one read and written.
Status CheckSameShape(const TableShape& src, const TableShape& dst, const std::string& from) {
  bool same = src.columns.size() == dst.columns.size() && src.key.size() == dst.key.size();
  for (std::size_t i = 0; same && i < dst.columns.size(); ++i) {
    bool found = false;
    for (const Column& c : src.columns) found = found || (c.name == dst.columns[i].name && c.type == dst.columns[i].type);
    same = found;
  }
  if (!same) {
    return MakeError(ErrorKind::kInvalidArgument, "schema_mismatch",
                     "table " + dst.name + " of " + from + " has other columns than the destination's");
  }
  if (dst.key.empty()) {
    return MakeError(ErrorKind::kInvalidArgument, "schema_mismatch", "table " + dst.name + " has no primary key");
  }
  for (int k : dst.key) {
    const ColumnType t = dst.columns[static_cast<std::size_t>(k)].type;
    if (t != ColumnType::kInt && t != ColumnType::kText) {
      return MakeError(ErrorKind::kInvalidArgument, "schema_mismatch",
                       "table " + dst.name + " has a key column that is neither an integer nor text");
    }
  }
  return {};
}

Json KeyJson(const TableShape& shape, const RowCells& row) {
  Json key = Json::array();
  for (int k : shape.key) {
    const Cell& c = row[static_cast<std::size_t>(k)];
    if (shape.columns[static_cast<std::size_t>(k)].type == ColumnType::kInt) {
      key.push_back(c.i);
    } else {
      key.push_back(c.s);
    }
  }
  return key;
}

RowCells KeyCells(const TableShape& shape, const Json& key) {
  RowCells cells;
  for (std::size_t i = 0; i < shape.key.size() && i < key.size(); ++i) {
    Cell c;
    c.null = false;
    if (shape.columns[static_cast<std::size_t>(shape.key[i])].type == ColumnType::kInt) {
      c.i = key[i].get<std::int64_t>();
    } else {
      c.s = key[i].get<std::string>();
    }
    cells.push_back(std::move(c));
  }
  return cells;
}

// A table's progress entry: {"after": [key of the last copied row], "rows": n, "done": bool}.
struct TableProgress {
  Json after = Json::array();
  std::int64_t rows = 0;
  bool done = false;
};

Result<TableProgress> LoadProgress(StoreEndpoint& dst, const std::string& table) {
  RA_ASSIGN_OR_RETURN(const auto text, dst.Progress("table:" + table));
  TableProgress p;
  if (!text) return p;
  const Json j = Json::parse(*text, nullptr, /*allow_exceptions=*/false);
  if (!j.is_object() || !j.contains("after") || !j["after"].is_array()) {
    return MakeError(ErrorKind::kIo, "migration_failed", "unreadable progress for table " + table + ": " + *text);
  }
  p.after = j["after"];
  p.rows = j.value("rows", std::int64_t{0});
  p.done = j.value("done", false);
  return p;
}

std::string ProgressText(const TableProgress& p) {
  return Json{{"after", p.after}, {"rows", p.rows}, {"done", p.done}}.dump();
}

// Copies `shape` from its last recorded key on; `batches` counts this run's commits.
Status CopyTable(StoreEndpoint& src, StoreEndpoint& dst, const TableShape& shape, const MigrateOptions& options,
                 int& batches) {
  RA_ASSIGN_OR_RETURN(TableProgress progress, LoadProgress(dst, shape.name));
  if (progress.done) return {};
  const std::string key = "table:" + shape.name;
  for (;;) {
    RA_ASSIGN_OR_RETURN(const std::vector<RowCells> rows, src.Read(shape, KeyCells(shape, progress.after), options.batch));
    if (rows.empty()) break;
    progress.after = KeyJson(shape, rows.back());
    progress.rows += static_cast<std::int64_t>(rows.size());
    RA_TRY(dst.Write(shape, rows, key, ProgressText(progress)));
    if (options.fault_stop_after_batches > 0 && ++batches >= options.fault_stop_after_batches) {
      return MakeError(ErrorKind::kUnavailable, "fault_stop",
                       "stopped by --fault-stop-after-batches after " + std::to_string(batches) + " batch(es), in table " +
                           shape.name);
    }
  }
  RA_TRY(dst.AfterTable(shape));
  progress.done = true;
  return dst.SetProgress(key, ProgressText(progress));
}

Result<std::string> Digest(StoreEndpoint& store, const TableShape& shape, int batch) {
  TableDigest digest(shape);
  RowCells after;
  for (;;) {
    RA_ASSIGN_OR_RETURN(const std::vector<RowCells> rows, store.Read(shape, after, batch));
    if (rows.empty()) break;
    for (const RowCells& row : rows) digest.Add(row);
    after.clear();
    for (int k : shape.key) after.push_back(rows.back()[static_cast<std::size_t>(k)]);
  }
  return digest.Hex();
}

// Refuses a destination with rows unless its progress says it is this source's migration.
Result<bool> ClaimDestination(StoreEndpoint& dst, const std::string& source) {
  RA_ASSIGN_OR_RETURN(const auto recorded, dst.Progress("source"));
  if (recorded) {
    if (*recorded == source) return true;
    return MakeError(ErrorKind::kConflict, "destination_not_empty",
                     "the destination " + dst.Name() + " holds a stopped migration from " + *recorded + ", not from " +
                         source);
  }
  for (const std::string& table : SchemaTables()) {
    RA_ASSIGN_OR_RETURN(const std::int64_t n, dst.Count(table));
    if (n > 0 && !IsLiveStateTable(table)) {
      return MakeError(ErrorKind::kConflict, "destination_not_empty",
                       "the destination " + dst.Name() + " is not empty (table " + table + " holds " +
                           std::to_string(n) + " rows); migrate into a new store");
    }
  }
  RA_TRY(dst.CreateProgress());
  RA_TRY(dst.SetProgress("source", source));
  return false;
}

}  // namespace

Result<MigrateReport> MigrateStore(const std::string& from, const std::string& to, const MigrateOptions& options) {
  RA_TRY(CheckStoreName(from));
  RA_TRY(CheckStoreName(to));
  if (options.batch < 1) return MakeError(ErrorKind::kInvalidArgument, "bad_batch", "--batch must be at least 1");
  if (SourceIdentity(from) == SourceIdentity(to)) {
    return MakeError(ErrorKind::kInvalidArgument, "same_store", "--from and --to name the same store");
  }
  RA_ASSIGN_OR_RETURN(Side src, OpenSide(from, /*destination=*/false));
  RA_ASSIGN_OR_RETURN(Side dst, OpenSide(to, /*destination=*/true));
  RA_TRY(CheckSourceVersion(*src.store, options));
  RA_TRY(dst.store->Upgrade());

  MigrateReport report{src.store->Name(), dst.store->Name(), LatestSchemaVersion(), false, {}, false};
  RA_ASSIGN_OR_RETURN(report.resumed, ClaimDestination(*dst.store, SourceIdentity(from)));

  std::vector<TableShape> shapes;
  int batches = 0;
  for (const std::string& table : SchemaTables()) {
    if (IsLiveStateTable(table)) continue;
    RA_ASSIGN_OR_RETURN(TableShape shape, dst.store->Shape(table));
    RA_ASSIGN_OR_RETURN(const TableShape source_shape, src.store->Shape(table));
    RA_TRY(CheckSameShape(source_shape, shape, src.store->Name()));
    RA_TRY(CopyTable(*src.store, *dst.store, shape, options, batches));
    shapes.push_back(std::move(shape));
  }

  report.ok = true;
  for (const std::string& table : SchemaTables()) {
    TableCheck check{table, !IsLiveStateTable(table), 0, 0, "", ""};
    RA_ASSIGN_OR_RETURN(check.source_rows, src.store->Count(table));
    RA_ASSIGN_OR_RETURN(check.destination_rows, dst.store->Count(table));
    if (check.copied) {
      const TableShape& shape = *std::find_if(shapes.begin(), shapes.end(), [&](const TableShape& s) { return s.name == table; });
      RA_ASSIGN_OR_RETURN(check.source_sha256, Digest(*src.store, shape, options.batch));
      RA_ASSIGN_OR_RETURN(check.destination_sha256, Digest(*dst.store, shape, options.batch));
    }
    report.ok = report.ok && check.Matches();
    report.tables.push_back(std::move(check));
  }
  if (report.ok) RA_TRY(dst.store->DropProgress());
  return report;
}

}  // namespace ra::service::ops
