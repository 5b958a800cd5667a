#include "service/store/sqlite/migrations.h"

#include <string>

#include "service/store/time_util.h"

namespace ra::service::sqlite {
namespace {

// SQLite's spelling: INTEGER PRIMARY KEY is the rowid, every integer is 64 bits, REAL is
// a double.
constexpr SqlDialect kSqlite = {"INTEGER PRIMARY KEY", "INTEGER PRIMARY KEY AUTOINCREMENT", "REAL", "INTEGER",
                                "BLOB", "json_extract(config, '$.from_job')"};

Result<int> CurrentVersion(Connection& conn) {
  RA_TRY(conn.Exec(kSchemaMigrationsTable));
  RA_TRY_STMT(stmt, conn, "SELECT COALESCE(MAX(version), 0) FROM schema_migrations");
  RA_TRY(stmt.Step());
  const int version = static_cast<int>(stmt.Int(0));
  stmt.Reset();
  return version;
}

}  // namespace

Result<int> ApplyMigrations(Connection& conn) { return ApplyMigrationsUpTo(conn, LatestSchemaVersion()); }

Result<int> ApplyMigrationsUpTo(Connection& conn, int version) {
  RA_ASSIGN_OR_RETURN(const int current, CurrentVersion(conn));
  RA_TRY(CheckNotTooNew(current));
  for (const Migration& m : Migrations()) {
    if (m.version <= current || m.version > version) continue;
    Transaction tx(conn);
    RA_TRY(tx.Begin());
    // Another process may have migrated while we waited for the write lock.
    RA_ASSIGN_OR_RETURN(const int again, CurrentVersion(conn));
    if (again >= m.version) continue;
    if (auto s = conn.Exec(MigrationDdl(m, kSqlite)); !s) return MigrationFailed(m.version, s.error());
    RA_TRY_STMT(ins, conn, "INSERT INTO schema_migrations (version, description, applied_at) VALUES (?, ?, ?)");
    ins.Bind(1, std::int64_t{m.version}).Bind(2, m.description).Bind(3, NowRfc3339());
    RA_TRY(ins.Run());
    RA_TRY(tx.Commit());
  }
  return CurrentVersion(conn);
}

}  // namespace ra::service::sqlite
