#include "service/store/migrations.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <string>
#include <string_view>

namespace ra::service {
namespace {

// The schema, once: each migration's DDL in the SQL both dialects read alike, with the
// column types they spell differently as placeholders (SqlDialect).
constexpr std::array<Migration, 7> kMigrations = {{
    {1, "rewards, jobs, job_rewards, artifacts",
     R"sql(
CREATE TABLE rewards (
  seq         {KEY},
  id          TEXT NOT NULL UNIQUE,
  name        TEXT NOT NULL UNIQUE,
  source      TEXT NOT NULL,
  params      TEXT NOT NULL,
  spec        TEXT NOT NULL,
  created_at  TEXT NOT NULL
);
CREATE TABLE jobs (
  seq              {KEY},
  id               TEXT NOT NULL UNIQUE,
  kind             TEXT NOT NULL,
  state            TEXT NOT NULL CHECK (state IN ('queued','running','succeeded','failed','cancelled')),
  progress         {REAL} NOT NULL DEFAULT 0,
  eta_s            {REAL},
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
  seq           {KEY},
  id            TEXT NOT NULL UNIQUE,
  job_id        TEXT NOT NULL REFERENCES jobs (id),
  name          TEXT NOT NULL,
  kind          TEXT NOT NULL,
  content_type  TEXT NOT NULL,
  size          {BIGINT} NOT NULL,
  data          {BYTES} NOT NULL,
  created_at    TEXT NOT NULL,
  UNIQUE (job_id, name)
);
)sql"},
    {2, "service metadata (key/value)",
     R"sql(
CREATE TABLE meta (
  key    TEXT PRIMARY KEY,
  value  TEXT NOT NULL
);
)sql"},
    {3, "webhook deliveries (outbox)",
     R"sql(
CREATE TABLE webhooks (
  seq              {KEY},
  id               TEXT NOT NULL UNIQUE,
  job_id           TEXT NOT NULL REFERENCES jobs (id),
  url              TEXT NOT NULL,
  state            TEXT NOT NULL CHECK (state IN ('pending','delivered','failed')),
  attempts         INTEGER NOT NULL DEFAULT 0,
  last_status      INTEGER NOT NULL DEFAULT 0,
  last_error       TEXT NOT NULL DEFAULT '',
  next_attempt_ms  {BIGINT} NOT NULL DEFAULT 0,
  created_at       TEXT NOT NULL,
  updated_at       TEXT NOT NULL,
  delivered_at     TEXT
);
CREATE INDEX webhooks_pending ON webhooks (state, next_attempt_ms);
CREATE INDEX webhooks_job ON webhooks (job_id);
)sql"},
    {4, "leases, crash counts and the last attempt's cause on jobs",
     R"sql(
ALTER TABLE jobs ADD COLUMN lease_owner TEXT;
ALTER TABLE jobs ADD COLUMN lease_expires_ms {BIGINT};
ALTER TABLE jobs ADD COLUMN crashes INTEGER NOT NULL DEFAULT 0;
ALTER TABLE jobs ADD COLUMN last_error TEXT;
CREATE INDEX jobs_lease ON jobs (state, lease_expires_ms);
)sql"},
    {5, "live workers (host, load, heartbeat) for /v1/workers",
     R"sql(
CREATE TABLE workers (
  id            TEXT PRIMARY KEY,
  host          TEXT NOT NULL,
  pid           INTEGER NOT NULL,
  concurrency   INTEGER NOT NULL,
  running       INTEGER NOT NULL DEFAULT 0,
  load_avg      {REAL} NOT NULL DEFAULT 0,
  state         TEXT NOT NULL,
  started_at    TEXT NOT NULL,
  heartbeat_at  TEXT NOT NULL,
  heartbeat_ms  {BIGINT} NOT NULL
);
CREATE INDEX workers_heartbeat ON workers (heartbeat_ms);
)sql"},
    {6, "tasks: a job's units of work, claimed by any worker",
     R"sql(
CREATE TABLE tasks (
  seq               {SERIAL_KEY},
  job_id            TEXT NOT NULL REFERENCES jobs(id),
  key               TEXT NOT NULL,
  spec              TEXT NOT NULL,
  state             TEXT NOT NULL CHECK (state IN ('queued','running','done','failed')),
  owner             TEXT,
  lease_expires_ms  {BIGINT},
  attempts          INTEGER NOT NULL DEFAULT 0,
  result            TEXT,
  error             TEXT,
  UNIQUE (job_id, key)
);
CREATE INDEX tasks_queue ON tasks (job_id, state, seq);
CREATE INDEX tasks_lease ON tasks (state, lease_expires_ms);
)sql"},
    // Retention (docs/operations.md, "Retention"): `from_job` is the job a later one builds
    // on, a column so "is this job still used?" is an index lookup; stores written before
    // this version learn it from their train jobs' configs, where it was kept.
    {7, "retention: pinned jobs and the job each one builds on",
     R"sql(
ALTER TABLE jobs ADD COLUMN pinned INTEGER NOT NULL DEFAULT 0;
ALTER TABLE jobs ADD COLUMN from_job TEXT;
UPDATE jobs SET from_job = {CONFIG_FROM_JOB} WHERE kind = 'train' AND config LIKE '%"from_job"%';
CREATE INDEX jobs_from_job ON jobs (from_job);
)sql"},
}};

void ReplaceAll(std::string& text, std::string_view from, std::string_view to) {
  for (std::size_t at = text.find(from); at != std::string::npos; at = text.find(from, at + to.size())) {
    text.replace(at, from.size(), to);
  }
}

// Tables whose rows are live processes' registrations (workers.cc in both backends).
constexpr std::array<std::string_view, 1> kLiveStateTables = {"workers"};

// The name after each "CREATE TABLE " in `ddl`, in order.
void AppendCreatedTables(std::string_view ddl, std::vector<std::string>& out) {
  constexpr std::string_view kCreate = "CREATE TABLE ";
  for (std::size_t at = ddl.find(kCreate); at != std::string_view::npos; at = ddl.find(kCreate, at)) {
    at += kCreate.size();
    std::size_t end = at;
    while (end < ddl.size() && (std::isalnum(static_cast<unsigned char>(ddl[end])) || ddl[end] == '_')) ++end;
    out.emplace_back(ddl.substr(at, end - at));
  }
}

}  // namespace

std::vector<std::string> SchemaTables() {
  std::vector<std::string> tables;
  for (const Migration& m : kMigrations) AppendCreatedTables(m.ddl, tables);
  return tables;
}

bool IsLiveStateTable(std::string_view table) {
  return std::find(kLiveStateTables.begin(), kLiveStateTables.end(), table) != kLiveStateTables.end();
}

std::span<const Migration> Migrations() { return kMigrations; }
int LatestSchemaVersion() { return kMigrations.back().version; }

std::string MigrationDdl(const Migration& m, const SqlDialect& d) {
  std::string sql = m.ddl;
  ReplaceAll(sql, "{SERIAL_KEY}", d.serial_key);
  ReplaceAll(sql, "{KEY}", d.row_key);
  ReplaceAll(sql, "{REAL}", d.real);
  ReplaceAll(sql, "{BIGINT}", d.bigint);
  ReplaceAll(sql, "{BYTES}", d.bytes);
  ReplaceAll(sql, "{CONFIG_FROM_JOB}", d.config_from_job);
  return sql;
}

Status CheckNotTooNew(int current) {
  if (current <= LatestSchemaVersion()) return {};
  return MakeError(ErrorKind::kIo, "store_too_new",
                   "the store has schema version " + std::to_string(current) + " but this build knows only up to " +
                       std::to_string(LatestSchemaVersion()) + "; use a newer rewardaudit");
}

std::unexpected<Error> MigrationFailed(int version, const Error& cause) {
  return MakeError(ErrorKind::kIo, "migration_failed",
                   "migration " + std::to_string(version) + " failed: " + cause.message);
}

}  // namespace ra::service
