// The SQLite side of `rewardaudit migrate` (migrate_table.h), over the store's own
// connection layer (service/store/sqlite/db.h).
#include <algorithm>
#include <filesystem>
#include <string>

#include "service/ops/migrate_table.h"
#include "service/store/sqlite/db.h"
#include "service/store/sqlite/migrations.h"

namespace ra::service::ops {
namespace {

using sqlite::Connection;
using sqlite::Statement;

std::string Question(int) { return "?"; }

Result<ColumnType> TypeOf(const std::string& table, const std::string& column, const std::string& declared) {
  // SQLite's column affinity, decided by the declared type's name as SQLite decides it
  // (INT before CHAR/TEXT before BLOB before REAL), for the names the schema uses.
  if (declared.find("INT") != std::string::npos) return ColumnType::kInt;
  if (declared.find("CHAR") != std::string::npos || declared.find("TEXT") != std::string::npos) return ColumnType::kText;
  if (declared.find("BLOB") != std::string::npos) return ColumnType::kBytes;
  if (declared.find("REAL") != std::string::npos || declared.find("DOUB") != std::string::npos) return ColumnType::kReal;
  return MakeError(ErrorKind::kInvalidArgument, "schema_mismatch",
                   table + "." + column + " has type '" + declared + "', which migrate cannot copy");
}

void BindCell(Statement& stmt, int index, const Column& column, const Cell& cell) {
  if (cell.null) {
    stmt.BindNull(index);
    return;
  }
  switch (column.type) {
    case ColumnType::kInt: stmt.Bind(index, cell.i); break;
    case ColumnType::kReal: stmt.Bind(index, cell.r); break;
    case ColumnType::kText: stmt.Bind(index, std::string_view(cell.s)); break;
    case ColumnType::kBytes: stmt.BindBlob(index, cell.s); break;
  }
}

Cell ReadCell(const Statement& stmt, int col, ColumnType type) {
  Cell c;
  if (stmt.Null(col)) return c;
  c.null = false;
  switch (type) {
    case ColumnType::kInt: c.i = stmt.Int(col); break;
    case ColumnType::kReal: c.r = stmt.Real(col); break;
    case ColumnType::kText: c.s = stmt.Text(col); break;
    case ColumnType::kBytes: c.s = stmt.Blob(col); break;
  }
  return c;
}

constexpr const char* kUpsertProgress =
    "INSERT INTO migration_progress (key, value) VALUES (?, ?) ON CONFLICT (key) DO UPDATE SET value = excluded.value";

class SqliteEndpoint final : public StoreEndpoint {
 public:
  SqliteEndpoint(std::string path, std::unique_ptr<Connection> conn) : path_(std::move(path)), conn_(std::move(conn)) {}

  std::string Name() const override { return path_; }

  Result<int> SchemaVersion() override {
    RA_ASSIGN_OR_RETURN(const bool has, HasTable("schema_migrations"));
    if (!has) return 0;
    RA_ASSIGN_OR_RETURN(Statement * stmt, conn_->Prepare("SELECT COALESCE(MAX(version), 0) FROM schema_migrations"));
    RA_TRY(stmt->Step());
    const int version = static_cast<int>(stmt->Int(0));
    stmt->Reset();
    return version;
  }

  Status Upgrade() override {
    // The store's own settings (service/store/sqlite/open.cc), and references checked while
    // rows arrive.
    RA_TRY(conn_->Exec("PRAGMA journal_mode = WAL; PRAGMA synchronous = NORMAL; PRAGMA foreign_keys = ON;"));
    RA_TRY(sqlite::ApplyMigrations(*conn_));
    return {};
  }

  Result<int> OtherSessions() override { return 0; }

  Result<TableShape> Shape(const std::string& table) override {
    RA_ASSIGN_OR_RETURN(Statement * stmt, conn_->Prepare("SELECT name, type, pk FROM pragma_table_info(?) ORDER BY cid"));
    stmt->Bind(1, std::string_view(table));
    TableShape shape{table, {}, {}};
    std::vector<std::pair<std::int64_t, int>> key;  // (position in the key, column)
    for (;;) {
      RA_ASSIGN_OR_RETURN(const bool row, stmt->Step());
      if (!row) break;
      auto type = TypeOf(table, stmt->Text(0), stmt->Text(1));
      if (!type) {
        stmt->Reset();
        return std::unexpected(type.error());
      }
      if (stmt->Int(2) > 0) key.emplace_back(stmt->Int(2), static_cast<int>(shape.columns.size()));
      shape.columns.push_back({stmt->Text(0), *type});
    }
    stmt->Reset();
    std::sort(key.begin(), key.end());
    for (const auto& k : key) shape.key.push_back(k.second);
    if (shape.columns.empty()) {
      return MakeError(ErrorKind::kInvalidArgument, "schema_mismatch", path_ + " has no table " + table);
    }
    return shape;
  }

  Result<std::int64_t> Count(const std::string& table) override {
    RA_ASSIGN_OR_RETURN(Statement * stmt, conn_->Prepare("SELECT count(*) FROM \"" + table + "\""));
    RA_TRY(stmt->Step());
    const std::int64_t n = stmt->Int(0);
    stmt->Reset();
    return n;
  }

  Result<std::vector<RowCells>> Read(const TableShape& shape, const RowCells& after, int limit) override {
    const KeySql key = KeyClauses(shape, &Question, "");
    const std::string sql = "SELECT " + ColumnList(shape) + " FROM \"" + shape.name + "\"" +
                            (after.empty() ? "" : " WHERE " + key.after) + " ORDER BY " + key.order + " LIMIT ?";
    RA_ASSIGN_OR_RETURN(Statement * stmt, conn_->Prepare(sql));
    int index = 1;
    for (std::size_t i = 0; i < after.size(); ++i) {
      BindCell(*stmt, index++, shape.columns[static_cast<std::size_t>(shape.key[i])], after[i]);
    }
    stmt->Bind(index, std::int64_t{limit});
    std::vector<RowCells> rows;
    for (;;) {
      RA_ASSIGN_OR_RETURN(const bool more, stmt->Step());
      if (!more) break;
      RowCells row;
      row.reserve(shape.columns.size());
      for (std::size_t c = 0; c < shape.columns.size(); ++c) {
        row.push_back(ReadCell(*stmt, static_cast<int>(c), shape.columns[c].type));
      }
      rows.push_back(std::move(row));
    }
    stmt->Reset();
    return rows;
  }

  Status Write(const TableShape& shape, const std::vector<RowCells>& rows, const std::string& key,
               const std::string& value) override {
    std::string marks;
    for (std::size_t i = 0; i < shape.columns.size(); ++i) marks += i == 0 ? "?" : ", ?";
    const std::string sql = "INSERT INTO \"" + shape.name + "\" (" + ColumnList(shape) + ") VALUES (" + marks + ")";
    sqlite::Transaction tx(*conn_);
    RA_TRY(tx.Begin());
    for (const RowCells& row : rows) {
      RA_ASSIGN_OR_RETURN(Statement * stmt, conn_->Prepare(sql));
      for (std::size_t c = 0; c < shape.columns.size(); ++c) BindCell(*stmt, static_cast<int>(c) + 1, shape.columns[c], row[c]);
      RA_TRY(stmt->Run());
      stmt->Reset();
    }
    RA_TRY(SetProgress(key, value));
    return tx.Commit();
  }

  Status AfterTable(const TableShape&) override { return {}; }

  Status CreateProgress() override {
    return conn_->Exec("CREATE TABLE IF NOT EXISTS migration_progress (key TEXT PRIMARY KEY, value TEXT NOT NULL)");
  }

  Result<std::optional<std::string>> Progress(const std::string& key) override {
    RA_ASSIGN_OR_RETURN(const bool has, HasTable(kProgressTable));
    if (!has) return std::nullopt;
    RA_ASSIGN_OR_RETURN(Statement * stmt, conn_->Prepare("SELECT value FROM migration_progress WHERE key = ?"));
    stmt->Bind(1, std::string_view(key));
    RA_ASSIGN_OR_RETURN(const bool row, stmt->Step());
    std::optional<std::string> value;
    if (row) value = stmt->Text(0);
    stmt->Reset();
    return value;
  }

  Status SetProgress(const std::string& key, const std::string& value) override {
    RA_ASSIGN_OR_RETURN(Statement * stmt, conn_->Prepare(kUpsertProgress));
    stmt->Bind(1, std::string_view(key)).Bind(2, std::string_view(value));
    RA_TRY(stmt->Run());
    stmt->Reset();
    return {};
  }

  Status DropProgress() override { return conn_->Exec("DROP TABLE IF EXISTS migration_progress"); }

 private:
  Result<bool> HasTable(const std::string& table) {
    RA_ASSIGN_OR_RETURN(Statement * stmt, conn_->Prepare("SELECT count(*) FROM sqlite_schema WHERE type = 'table' AND name = ?"));
    stmt->Bind(1, std::string_view(table));
    RA_TRY(stmt->Step());
    const bool has = stmt->Int(0) > 0;
    stmt->Reset();
    return has;
  }

  std::string path_;
  std::unique_ptr<Connection> conn_;
};

}  // namespace

Result<std::unique_ptr<StoreEndpoint>> OpenSqliteEndpoint(const std::string& path, bool create) {
  std::error_code ec;
  if (!create && !std::filesystem::exists(path, ec)) {
    return MakeError(ErrorKind::kInvalidArgument, "store_missing", "no store at " + path);
  }
  RA_ASSIGN_OR_RETURN(auto conn, Connection::Open(path, /*read_only=*/false, /*busy_timeout_ms=*/5000));
  return std::unique_ptr<StoreEndpoint>(new SqliteEndpoint(path, std::move(conn)));
}

}  // namespace ra::service::ops
