// The PostgreSQL side of `rewardaudit migrate` (migrate_table.h), over the store's own
// connection layer (service/store/postgres/db.h). Values travel as text (reals in their
// shortest exact form) except bytea, which goes in as raw bytes and comes back hex-encoded.
#include <algorithm>
#include <charconv>
#include <string>

#include "service/ops/migrate_table.h"
#include "service/store/postgres/db.h"
#include "service/store/postgres/migrations.h"
#include "service/store/store.h"

namespace ra::service::ops {
namespace {

using pg::Connection;
using pg::Param;

std::string Dollar(int i) { return "$" + std::to_string(i + 1); }

// Bytewise order of text keys, as SQLite's BINARY collation orders them.
constexpr const char* kByteOrder = " COLLATE \"C\"";

Result<ColumnType> TypeOf(const std::string& table, const std::string& column, const std::string& type) {
  if (type == "bigint" || type == "integer" || type == "smallint") return ColumnType::kInt;
  if (type == "double precision" || type == "real") return ColumnType::kReal;
  if (type == "text" || type == "character varying" || type == "character") return ColumnType::kText;
  if (type == "bytea") return ColumnType::kBytes;
  return MakeError(ErrorKind::kInvalidArgument, "schema_mismatch",
                   table + "." + column + " has type '" + type + "', which migrate cannot copy");
}

std::string ShortestReal(double v) {
  char buf[32];
  const auto end = std::to_chars(buf, buf + sizeof buf, v).ptr;
  return std::string(buf, end);
}

Param ParamOf(const Column& column, const Cell& cell) {
  if (cell.null) return Param{};
  switch (column.type) {
    case ColumnType::kInt: return pg::Int(cell.i);
    case ColumnType::kReal: return pg::Text(ShortestReal(cell.r));  // float8in reads it back exactly
    case ColumnType::kText: return pg::Text(cell.s);
    case ColumnType::kBytes: return pg::Bytes(cell.s);
  }
  return Param{};
}

int HexDigit(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

// bytea's text output (bytea_output = hex, the default since 9.0): "\x" and two digits a byte.
Result<std::string> DecodeBytea(const std::string& text) {
  if (!text.starts_with("\\x") || text.size() % 2 != 0) {
    return MakeError(ErrorKind::kIo, "store_error", "unexpected bytea text (is bytea_output 'hex'?)");
  }
  std::string out;
  out.reserve(text.size() / 2 - 1);
  for (std::size_t i = 2; i < text.size(); i += 2) {
    const int hi = HexDigit(text[i]), lo = HexDigit(text[i + 1]);
    if (hi < 0 || lo < 0) return MakeError(ErrorKind::kIo, "store_error", "bad hex digit in bytea text");
    out.push_back(static_cast<char>(hi * 16 + lo));
  }
  return out;
}

Result<Cell> ReadCell(const pg::Rows& rows, int row, int col, ColumnType type) {
  Cell c;
  if (rows.Null(row, col)) return c;
  c.null = false;
  const std::string text = rows.Text(row, col);
  switch (type) {
    case ColumnType::kInt: c.i = rows.Int(row, col); break;
    case ColumnType::kReal: {
      const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), c.r);
      if (ec != std::errc() || end != text.data() + text.size()) {
        return MakeError(ErrorKind::kIo, "store_error", "unexpected double precision text '" + text + "'");
      }
      break;
    }
    case ColumnType::kText: c.s = text; break;
    case ColumnType::kBytes: {
      RA_ASSIGN_OR_RETURN(c.s, DecodeBytea(text));
      break;
    }
  }
  return c;
}

constexpr const char* kUpsertProgress =
    "INSERT INTO migration_progress (key, value) VALUES ($1, $2) ON CONFLICT (key) DO UPDATE SET value = excluded.value";

constexpr const char* kShapeSql = R"sql(
SELECT c.column_name, c.data_type,
       COALESCE((SELECT k.ordinal_position
                   FROM information_schema.table_constraints t
                   JOIN information_schema.key_column_usage k
                     ON k.constraint_name = t.constraint_name AND k.table_schema = t.table_schema
                    AND k.table_name = t.table_name
                  WHERE t.constraint_type = 'PRIMARY KEY' AND t.table_schema = c.table_schema
                    AND t.table_name = c.table_name AND k.column_name = c.column_name), 0)
  FROM information_schema.columns c
 WHERE c.table_schema = current_schema() AND c.table_name = $1
 ORDER BY c.ordinal_position)sql";

class PostgresEndpoint final : public StoreEndpoint {
 public:
  PostgresEndpoint(std::string url, std::unique_ptr<Connection> conn) : url_(std::move(url)), conn_(std::move(conn)) {}

  std::string Name() const override { return RedactedStore(url_); }

  Result<int> SchemaVersion() override {
    RA_ASSIGN_OR_RETURN(const bool has, HasTable("schema_migrations"));
    if (!has) return 0;
    RA_PG_TRY(rows, conn_->Exec("SELECT COALESCE(MAX(version), 0) FROM schema_migrations"));
    return static_cast<int>(rows->Int(0, 0));
  }

  Status Upgrade() override {
    RA_TRY(pg::ApplyMigrations(*conn_));
    return {};
  }

  Result<int> OtherSessions() override {
    RA_PG_TRY(rows, conn_->Exec("SELECT count(*) FROM pg_stat_activity WHERE datname = current_database() "
                                "AND pid <> pg_backend_pid() AND backend_type = 'client backend'"));
    return static_cast<int>(rows->Int(0, 0));
  }

  Result<TableShape> Shape(const std::string& table) override {
    RA_PG_TRY(rows, conn_->Exec(kShapeSql, {pg::Text(table)}));
    TableShape shape{table, {}, {}};
    std::vector<std::pair<std::int64_t, int>> key;
    for (int r = 0; r < rows->Count(); ++r) {
      RA_ASSIGN_OR_RETURN(const ColumnType type, TypeOf(table, rows->Text(r, 0), rows->Text(r, 1)));
      if (rows->Int(r, 2) > 0) key.emplace_back(rows->Int(r, 2), static_cast<int>(shape.columns.size()));
      shape.columns.push_back({rows->Text(r, 0), type});
    }
    std::sort(key.begin(), key.end());
    for (const auto& k : key) shape.key.push_back(k.second);
    if (shape.columns.empty()) {
      return MakeError(ErrorKind::kInvalidArgument, "schema_mismatch", Name() + " has no table " + table);
    }
    return shape;
  }

  Result<std::int64_t> Count(const std::string& table) override {
    RA_PG_TRY(rows, conn_->Exec("SELECT count(*) FROM \"" + table + "\""));
    return rows->Int(0, 0);
  }

  Result<std::vector<RowCells>> Read(const TableShape& shape, const RowCells& after, int limit) override {
    const KeySql key = KeyClauses(shape, &Dollar, kByteOrder);
    std::vector<Param> params;
    for (std::size_t i = 0; i < after.size(); ++i) {
      params.push_back(ParamOf(shape.columns[static_cast<std::size_t>(shape.key[i])], after[i]));
    }
    params.push_back(pg::Int(limit));
    const std::string sql = "SELECT " + ColumnList(shape) + " FROM \"" + shape.name + "\"" +
                            (after.empty() ? "" : " WHERE " + key.after) + " ORDER BY " + key.order + " LIMIT " +
                            Dollar(static_cast<int>(after.size()));
    RA_PG_TRY(rows, conn_->Exec(sql, params));
    std::vector<RowCells> out;
    out.reserve(static_cast<std::size_t>(rows->Count()));
    for (int r = 0; r < rows->Count(); ++r) {
      RowCells row;
      for (std::size_t c = 0; c < shape.columns.size(); ++c) {
        RA_ASSIGN_OR_RETURN(Cell cell, ReadCell(*rows, r, static_cast<int>(c), shape.columns[c].type));
        row.push_back(std::move(cell));
      }
      out.push_back(std::move(row));
    }
    return out;
  }

  Status Write(const TableShape& shape, const std::vector<RowCells>& rows, const std::string& key,
               const std::string& value) override {
    std::string marks;
    for (std::size_t i = 0; i < shape.columns.size(); ++i) marks += (i == 0 ? "" : ", ") + Dollar(static_cast<int>(i));
    // OVERRIDING SYSTEM VALUE: identity keys (GENERATED ALWAYS) take the source's values.
    const std::string sql = "INSERT INTO \"" + shape.name + "\" (" + ColumnList(shape) +
                            ") OVERRIDING SYSTEM VALUE VALUES (" + marks + ")";
    pg::Transaction tx(*conn_);
    RA_TRY(tx.Begin());
    for (const RowCells& row : rows) {
      std::vector<Param> params;
      params.reserve(shape.columns.size());
      for (std::size_t c = 0; c < shape.columns.size(); ++c) params.push_back(ParamOf(shape.columns[c], row[c]));
      RA_TRY(conn_->Exec(sql, params));
    }
    RA_TRY(SetProgress(key, value));
    return tx.Commit();
  }

  Status AfterTable(const TableShape& shape) override {
    if (shape.key.size() != 1 || shape.columns[static_cast<std::size_t>(shape.key[0])].type != ColumnType::kInt) return {};
    const std::string column = shape.columns[static_cast<std::size_t>(shape.key[0])].name;
    // setval is strict: no sequence behind the column, or no rows, leaves everything as it is.
    RA_TRY(conn_->Exec("SELECT setval(pg_get_serial_sequence($1, $2), (SELECT MAX(\"" + column + "\") FROM \"" +
                           shape.name + "\"))",
                       {pg::Text(shape.name), pg::Text(column)}));
    return {};
  }

  Status CreateProgress() override {
    return conn_->Script("CREATE TABLE IF NOT EXISTS migration_progress (key TEXT PRIMARY KEY, value TEXT NOT NULL)");
  }

  Result<std::optional<std::string>> Progress(const std::string& key) override {
    RA_ASSIGN_OR_RETURN(const bool has, HasTable(kProgressTable));
    if (!has) return std::nullopt;
    RA_PG_TRY(rows, conn_->Exec("SELECT value FROM migration_progress WHERE key = $1", {pg::Text(key)}));
    if (rows->Count() == 0) return std::nullopt;
    return rows->Text(0, 0);
  }

  Status SetProgress(const std::string& key, const std::string& value) override {
    RA_TRY(conn_->Exec(kUpsertProgress, {pg::Text(key), pg::Text(value)}));
    return {};
  }

  Status DropProgress() override { return conn_->Script("DROP TABLE IF EXISTS migration_progress"); }

 private:
  Result<bool> HasTable(const std::string& table) {
    RA_PG_TRY(rows, conn_->Exec("SELECT count(*) FROM pg_tables WHERE schemaname = current_schema() AND tablename = $1",
                                {pg::Text(table)}));
    return rows->Int(0, 0) > 0;
  }

  std::string url_;
  std::unique_ptr<Connection> conn_;
};

}  // namespace

Result<std::unique_ptr<StoreEndpoint>> OpenPostgresEndpoint(const std::string& url) {
  RA_ASSIGN_OR_RETURN(auto conn, Connection::Open(url));
  return std::unique_ptr<StoreEndpoint>(new PostgresEndpoint(url, std::move(conn)));
}

}  // namespace ra::service::ops
