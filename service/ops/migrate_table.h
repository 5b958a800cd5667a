// One store seen as tables of typed rows, the same way for both backends, so `rewardaudit
// migrate` (store_migrate.h) copies and checks a table without knowing its columns: they
// are read from the database's catalogue, the tables from the schema description
// (service/store/migrations.h SchemaTables). docs/operations.md, "Moving to PostgreSQL".
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "common/error.h"

namespace ra::service::ops {

// The four kinds of value the schema's columns hold, whichever way a dialect spells them
// (SQLite INTEGER / PostgreSQL integer and bigint, REAL / double precision, TEXT / text,
// BLOB / bytea).
enum class ColumnType { kInt, kReal, kText, kBytes };

struct Cell {
  bool null = true;    // SQL NULL; the fields below are then unset
  std::int64_t i = 0;  // kInt
  double r = 0;        // kReal
  std::string s;       // kText (UTF-8) and kBytes (raw)
};
using RowCells = std::vector<Cell>;  // one cell per TableShape column, in its order

struct Column {
  std::string name;
  ColumnType type = ColumnType::kText;
};

struct TableShape {
  std::string name;
  std::vector<Column> columns;  // the catalogue's order
  std::vector<int> key;         // indexes into columns: the primary key, in its order
};

// Text keys are ordered bytewise on both sides (PostgreSQL: COLLATE "C", SQLite's BINARY),
// so "primary-key order" is one order whichever side reads.
class StoreEndpoint {
 public:
  virtual ~StoreEndpoint() = default;
  virtual std::string Name() const = 0;  // the store as logs may show it (password redacted)
  // The highest applied schema version; 0 for a store without rewardaudit's schema.
  virtual Result<int> SchemaVersion() = 0;
  // Applies this build's migrations (service/store/*/migrations.cc).
  virtual Status Upgrade() = 0;
  // Sessions other than ours using the store (PostgreSQL; a SQLite store answers 0: its
  // server lock speaks for it).
  virtual Result<int> OtherSessions() = 0;
  virtual Result<TableShape> Shape(const std::string& table) = 0;
  virtual Result<std::int64_t> Count(const std::string& table) = 0;
  // Up to `limit` rows in primary-key order whose key comes after `after` (the key cells of
  // the last row already read; empty: from the first row).
  virtual Result<std::vector<RowCells>> Read(const TableShape& shape, const RowCells& after, int limit) = 0;
  // Inserts `rows` (keeping their keys, identity columns included) and sets the progress
  // entry `key` to `value`, in one transaction: a migrate killed at any point has copied
  // whole batches and recorded exactly those.
  virtual Status Write(const TableShape& shape, const std::vector<RowCells>& rows, const std::string& key,
                       const std::string& value) = 0;
  // After the last batch of a table: a sequence behind its integer key moves past the
  // copied rows, so the next insert does not collide (PostgreSQL; SQLite needs nothing).
  virtual Status AfterTable(const TableShape& shape) = 0;

  // The migration's own bookkeeping: a key/value table kept outside the schema description
  // (kProgressTable), made by the first Write's caller and dropped after a good check.
  virtual Status CreateProgress() = 0;
  virtual Result<std::optional<std::string>> Progress(const std::string& key) = 0;  // nullopt: no entry/table
  virtual Status SetProgress(const std::string& key, const std::string& value) = 0;
  virtual Status DropProgress() = 0;
};

inline constexpr const char* kProgressTable = "migration_progress";

// The store `db` (a SQLite path or postgresql:// URL), opened for the copy. A SQLite file
// that does not exist is created only when `create` (kInvalidArgument "store_missing"
// otherwise); nothing is migrated here.
Result<std::unique_ptr<StoreEndpoint>> OpenSqliteEndpoint(const std::string& path, bool create);
Result<std::unique_ptr<StoreEndpoint>> OpenPostgresEndpoint(const std::string& url);

// The SQL of a key comparison and order over `shape`'s key, with one placeholder per key
// column made by `placeholder(i)` (0-based) and each text column wrapped by `text_key`.
struct KeySql {
  std::string after;  // "(k1, k2) > (?, ?)"
  std::string order;  // "k1, k2"
};
KeySql KeyClauses(const TableShape& shape, std::string (*placeholder)(int), const char* text_collate);

// `columns` joined with ", ", each double-quoted.
std::string ColumnList(const TableShape& shape);

}  // namespace ra::service::ops
