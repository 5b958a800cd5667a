#include "service/store/postgres_migrations.h"

#include <array>
#include <string>

#include "service/store/migrations.h"
#include "service/store/time_util.h"

namespace ra::service {
namespace {

struct PgMigration {
  int version;
  const char* sql;
};

// Descriptions come from migrations.cc, so both backends record the same history.
constexpr std::array<PgMigration, 6> kPgMigrations = {{
    {1, R"sql(
CREATE TABLE rewards (
  seq         BIGINT GENERATED ALWAYS AS IDENTITY PRIMARY KEY,
  id          TEXT NOT NULL UNIQUE,
  name        TEXT NOT NULL UNIQUE,
  source      TEXT NOT NULL,
  params      TEXT NOT NULL,
  spec        TEXT NOT NULL,
  created_at  TEXT NOT NULL
);
CREATE TABLE jobs (
  seq              BIGINT GENERATED ALWAYS AS IDENTITY PRIMARY KEY,
  id               TEXT NOT NULL UNIQUE,
  kind             TEXT NOT NULL,
  state            TEXT NOT NULL CHECK (state IN ('queued','running','succeeded','failed','cancelled')),
  progress         DOUBLE PRECISION NOT NULL DEFAULT 0,
  eta_s            DOUBLE PRECISION,
  config           TEXT NOT NULL,
  config_hash      TEXT NOT NULL,
  result           TEXT,
  error            TEXT,
  attempts         INTEGER NOT NULL DEFAULT 0,
  cancel_requested INTEGER NOT NULL DEFAULT 0,
  created_at       TEXT NOT NULL,
  started_at       TEXT,
  finished_at      TEXT,
  updated_at       TEXT NOT NULL
);
CREATE INDEX jobs_state_seq ON jobs (state, seq);
CREATE INDEX jobs_kind_seq ON jobs (kind, seq);
CREATE INDEX jobs_hash ON jobs (config_hash);
CREATE TABLE job_rewards (
  job_id     TEXT NOT NULL REFERENCES jobs (id),
  reward_id  TEXT NOT NULL,
  PRIMARY KEY (job_id, reward_id)
);
CREATE INDEX job_rewards_reward ON job_rewards (reward_id);
CREATE TABLE artifacts (
  seq           BIGINT GENERATED ALWAYS AS IDENTITY PRIMARY KEY,
  id            TEXT NOT NULL UNIQUE,
  job_id        TEXT NOT NULL REFERENCES jobs (id),
  name          TEXT NOT NULL,
  kind          TEXT NOT NULL,
  content_type  TEXT NOT NULL,
  size          BIGINT NOT NULL,
  data          BYTEA NOT NULL,
  created_at    TEXT NOT NULL,
  UNIQUE (job_id, name)
);
)sql"},
    {2, R"sql(
CREATE TABLE meta (
  key    TEXT PRIMARY KEY,
  value  TEXT NOT NULL
);
)sql"},
    {3, R"sql(
CREATE TABLE webhooks (
  seq              BIGINT GENERATED ALWAYS AS IDENTITY PRIMARY KEY,
  id               TEXT NOT NULL UNIQUE,
  job_id           TEXT NOT NULL REFERENCES jobs (id),
  url              TEXT NOT NULL,
  state            TEXT NOT NULL CHECK (state IN ('pending','delivered','failed')),
  attempts         INTEGER NOT NULL DEFAULT 0,
  last_status      INTEGER NOT NULL DEFAULT 0,
  last_error       TEXT NOT NULL DEFAULT '',
  next_attempt_ms  BIGINT NOT NULL DEFAULT 0,
  created_at       TEXT NOT NULL,
  updated_at       TEXT NOT NULL,
  delivered_at     TEXT
);
CREATE INDEX webhooks_pending ON webhooks (state, next_attempt_ms);
CREATE INDEX webhooks_job ON webhooks (job_id);
)sql"},
    {4, R"sql(
ALTER TABLE jobs ADD COLUMN lease_owner TEXT;
ALTER TABLE jobs ADD COLUMN lease_expires_ms BIGINT;
ALTER TABLE jobs ADD COLUMN crashes INTEGER NOT NULL DEFAULT 0;
ALTER TABLE jobs ADD COLUMN last_error TEXT;
CREATE INDEX jobs_lease ON jobs (state, lease_expires_ms);
)sql"},
    {5, R"sql(
CREATE TABLE workers (
  id            TEXT PRIMARY KEY,
  host          TEXT NOT NULL,
  pid           INTEGER NOT NULL,
  concurrency   INTEGER NOT NULL,
  running       INTEGER NOT NULL DEFAULT 0,
  load_avg      DOUBLE PRECISION NOT NULL DEFAULT 0,
  state         TEXT NOT NULL,
  started_at    TEXT NOT NULL,
  heartbeat_at  TEXT NOT NULL,
  heartbeat_ms  BIGINT NOT NULL
);
CREATE INDEX workers_heartbeat ON workers (heartbeat_ms);
)sql"},
    {6, R"sql(
CREATE TABLE tasks (
  seq               BIGSERIAL PRIMARY KEY,
  job_id            TEXT NOT NULL REFERENCES jobs(id),
  key               TEXT NOT NULL,
  spec              TEXT NOT NULL,
  state             TEXT NOT NULL CHECK (state IN ('queued','running','done','failed')),
  owner             TEXT,
  lease_expires_ms  BIGINT,
  attempts          INTEGER NOT NULL DEFAULT 0,
  result            TEXT,
  error             TEXT,
  UNIQUE (job_id, key)
);
CREATE INDEX tasks_queue ON tasks (job_id, state, seq);
CREATE INDEX tasks_lease ON tasks (state, lease_expires_ms);
)sql"},
}};

// An arbitrary constant naming "rewardaudit schema migration" among advisory locks.
constexpr std::int64_t kMigrationLock = 0x7261'6d69'6772;

}  // namespace

Result<int> ApplyPostgresMigrations(pg::Connection& conn) {
  static_assert(kPgMigrations.size() == 6);
  if (LatestSchemaVersion() != kPgMigrations.back().version) {
    return MakeError(ErrorKind::kInternal, "migrations_out_of_step",
                     "the PostgreSQL migrations do not reach the SQLite schema version");
  }
  pg::Transaction tx(conn);
  RA_TRY(tx.Begin());
  RA_TRY(conn.Exec("SELECT pg_advisory_xact_lock($1)", {pg::Int(kMigrationLock)}));
  RA_TRY(conn.Script("CREATE TABLE IF NOT EXISTS schema_migrations ("
                     " version INTEGER PRIMARY KEY, description TEXT NOT NULL, applied_at TEXT NOT NULL)"));
  auto current = conn.Exec("SELECT COALESCE(MAX(version), 0) FROM schema_migrations");
  if (!current) return std::unexpected(current.error());
  const int version = static_cast<int>(current->Int(0, 0));
  if (version > LatestSchemaVersion()) {
    return MakeError(ErrorKind::kIo, "store_too_new",
                     "the store has schema version " + std::to_string(version) + " but this build knows only up to " +
                         std::to_string(LatestSchemaVersion()) + "; use a newer rewardaudit");
  }
  const auto descriptions = Migrations();
  for (const PgMigration& m : kPgMigrations) {
    if (m.version <= version) continue;
    if (auto s = conn.Script(m.sql); !s) {
      return MakeError(ErrorKind::kIo, "migration_failed",
                       "migration " + std::to_string(m.version) + " failed: " + s.error().message);
    }
    auto ins = conn.Exec("INSERT INTO schema_migrations (version, description, applied_at) VALUES ($1, $2, $3)",
                         {pg::Int(m.version), pg::Text(descriptions[static_cast<std::size_t>(m.version - 1)].description),
                          pg::Text(NowRfc3339())});
    if (!ins) return std::unexpected(ins.error());
  }
  RA_TRY(tx.Commit());
  return LatestSchemaVersion();
}

}  // namespace ra::service
