// Schema migrations, versioned in code, once for both dialects: each version's
// description and DDL, written with placeholders for the column types SQLite and
// PostgreSQL spell differently (sqlite/migrations.cc and postgres/migrations.cc fill them
// in and apply them). Each migration runs once and is recorded in schema_migrations; a
// database written by a newer version (higher schema version than we know) is refused
// rather than guessed at. tests/store/store_schema_test.cc reads both catalogues back and
// holds them equal, column by column.
#pragma once

#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "common/error.h"

namespace ra::service {

struct Migration {
  int version;              // 1, 2, … in order
  const char* description;  // one line, stored with the applied row
  const char* ddl;          // one or more statements, with SqlDialect's placeholders
};

std::span<const Migration> Migrations();
int LatestSchemaVersion();

// The tables the migrations create, in the order they create them (so each comes after
// the tables it references), read from their DDL: a whole-store copy (`rewardaudit
// migrate`, docs/operations.md "Moving to PostgreSQL") follows this list, so a table a new
// migration adds is copied without further work. schema_migrations is not in it.
std::vector<std::string> SchemaTables();
// A table holding the state of live processes rather than data (a worker's heartbeat
// row): a copy of the store leaves it out, since the processes it describes are not
// running against the copy; they register again where they run.
bool IsLiveStateTable(std::string_view table);

// How a dialect spells the column types the two do not share.
struct SqlDialect {
  const char* row_key;     // {KEY}: a table's sequence number as its primary key
  const char* serial_key;  // {SERIAL_KEY}: the same, never reused after a delete
  const char* real;        // {REAL}: a double
  const char* bigint;      // {BIGINT}: a 64-bit integer (Unix ms, sizes)
  const char* bytes;       // {BYTES}: raw bytes
  const char* config_from_job;  // {CONFIG_FROM_JOB}: the text of jobs.config's "from_job" member
};
// `m`'s DDL in dialect `d`.
std::string MigrationDdl(const Migration& m, const SqlDialect& d);

// kIo "store_too_new" when a database at `current` was written by a newer build.
Status CheckNotTooNew(int current);
// kIo "migration_failed" for migration `version`, which failed with `cause`.
std::unexpected<Error> MigrationFailed(int version, const Error& cause);

// The statement that creates the table of applied versions (the same in both dialects).
inline constexpr const char* kSchemaMigrationsTable =
    "CREATE TABLE IF NOT EXISTS schema_migrations ("
    " version INTEGER PRIMARY KEY, description TEXT NOT NULL, applied_at TEXT NOT NULL)";

}  // namespace ra::service
