#include "service/store/postgres/migrations.h"

#include <algorithm>
#include <string>

#include "service/store/time_util.h"

namespace ra::service::pg {
namespace {

// PostgreSQL's spelling: identity keys, DOUBLE PRECISION (PostgreSQL's REAL is single
// precision), BIGINT for milliseconds and sizes, BYTEA for artifact bytes.
constexpr SqlDialect kPostgres = {"BIGINT GENERATED ALWAYS AS IDENTITY PRIMARY KEY", "BIGSERIAL PRIMARY KEY",
                                  "DOUBLE PRECISION", "BIGINT", "BYTEA", "(config::jsonb ->> 'from_job')"};

// An arbitrary constant naming "rewardaudit schema migration" among advisory locks.
constexpr std::int64_t kMigrationLock = 0x7261'6d69'6772;

}  // namespace

Result<int> ApplyMigrations(Connection& conn) { return ApplyMigrationsUpTo(conn, LatestSchemaVersion()); }

Result<int> ApplyMigrationsUpTo(Connection& conn, int up_to) {
  Transaction tx(conn);
  RA_TRY(tx.Begin());
  RA_TRY(conn.Exec("SELECT pg_advisory_xact_lock($1)", {Int(kMigrationLock)}));
  RA_TRY(conn.Script(kSchemaMigrationsTable));
  RA_PG_TRY(current, conn.Exec("SELECT COALESCE(MAX(version), 0) FROM schema_migrations"));
  const int version = static_cast<int>(current->Int(0, 0));
  RA_TRY(CheckNotTooNew(version));
  for (const Migration& m : Migrations()) {
    if (m.version <= version || m.version > up_to) continue;
    if (auto s = conn.Script(MigrationDdl(m, kPostgres)); !s) return MigrationFailed(m.version, s.error());
    RA_TRY(conn.Exec("INSERT INTO schema_migrations (version, description, applied_at) VALUES ($1, $2, $3)",
                     {Int(m.version), Text(m.description), Text(NowRfc3339())}));
  }
  RA_TRY(tx.Commit());
  return std::max(version, std::min(up_to, LatestSchemaVersion()));
}

}  // namespace ra::service::pg
