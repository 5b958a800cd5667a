// `rewardaudit migrate` (service/ops/store_migrate.h) on small stores written row by row:
// SQLite to SQLite, SQLite to PostgreSQL and back with the same checksums, a run stopped
// after a few batches and resumed, and the refusals. Rows hold the values that differ most
// between the dialects: NULLs, doubles that need 17 digits, bytes with zeros, text keys
// whose bytewise order is not a locale's.
#include <gtest/gtest.h>

#include <map>
#include <string>

#include "service/ops/migrate_checksum.h"
#include "service/ops/store_migrate.h"
#include "service/server_lock.h"
#include "service/store/sqlite/db.h"
#include "service/store/store.h"
#include "tests/service/test_util.h"
#include "tests/store/pg_test_db.h"

namespace ra::service {
namespace {

using ops::MigrateOptions;
using ops::MigrateReport;
using ops::MigrateStore;

constexpr const char* kRows = R"sql(
INSERT INTO rewards (id, name, source, params, spec, created_at) VALUES
  ('rwd_B', 'upper', 'reward x', '{}', '{}', '2026-01-01T00:00:00Z'),
  ('rwd_a', 'lower', 'reward y — ü', '{"w":0.1}', '{}', '2026-01-01T00:00:01Z');
INSERT INTO jobs (id, kind, state, progress, eta_s, config, config_hash, result, error, attempts, created_at,
                  started_at, finished_at, updated_at, lease_owner, lease_expires_ms, crashes, last_error) VALUES
  ('job_1', 'rank', 'succeeded', 1, NULL, '{"a":1}', 'h1', '{"r":[0.30000000000000004]}', NULL, 1,
   '2026-01-01T00:00:02Z', '2026-01-01T00:00:03Z', '2026-01-01T00:00:04Z', '2026-01-01T00:00:04Z', NULL, NULL, 0, NULL),
  ('job_2', 'train', 'failed', 0.1, 12.5, '{}', 'h2', NULL, 'boom', 3,
   '2026-01-01T00:00:05Z', NULL, NULL, '2026-01-01T00:00:05Z', 'w1', 1767225600123, 2, 'crashed'),
  ('job_3', 'gate', 'queued', 1e-300, -0.0, '{}', 'h3', NULL, NULL, 0,
   '2026-01-01T00:00:06Z', NULL, NULL, '2026-01-01T00:00:06Z', NULL, NULL, 0, NULL);
INSERT INTO job_rewards (job_id, reward_id) VALUES ('job_1', 'rwd_a'), ('job_1', 'rwd_B'), ('job_2', 'rwd_a');
INSERT INTO artifacts (id, job_id, name, kind, content_type, size, data, created_at) VALUES
  ('art_1', 'job_1', 'ranking.csv', 'csv', 'text/csv', 4, X'610062FF', '2026-01-01T00:00:04Z'),
  ('art_2', 'job_1', 'model.bin', 'model', 'application/octet-stream', 0, X'', '2026-01-01T00:00:04Z');
INSERT INTO meta (key, value) VALUES ('Z', '1'), ('a', '2');
INSERT INTO webhooks (id, job_id, url, state, created_at, updated_at) VALUES
  ('wh_1', 'job_1', 'http://ci/hook', 'delivered', '2026-01-01T00:00:04Z', '2026-01-01T00:00:05Z');
INSERT INTO workers (id, host, pid, concurrency, state, started_at, heartbeat_at, heartbeat_ms) VALUES
  ('w1', 'h', 1, 1, 'idle', '2026-01-01T00:00:00Z', '2026-01-01T00:00:00Z', 0);
INSERT INTO tasks (job_id, key, spec, state, result) VALUES
  ('job_1', 't0', '{}', 'done', '{"x":1}'), ('job_1', 't1', '{}', 'done', NULL), ('job_2', 'T', '{}', 'queued', NULL);
)sql";

// A SQLite store at the current schema holding kRows.
std::string WriteSource(testing::TempDir& dir) {
  const std::string path = dir.File("source.db");
  { EXPECT_TRUE(OpenStore(path, 1)); }
  auto conn = sqlite::Connection::Open(path, false, 1000);
  EXPECT_TRUE(conn);
  const auto s = (*conn)->Exec(kRows);
  EXPECT_TRUE(s) << (s ? "" : s.error().message);
  return path;
}

std::map<std::string, std::string> Digests(const MigrateReport& r, bool destination) {
  std::map<std::string, std::string> out;
  for (const auto& t : r.tables) out[t.table] = destination ? t.destination_sha256 : t.source_sha256;
  return out;
}

void ExpectServedAlike(const std::string& a, const std::string& b) {
  auto x = OpenStore(a, 1);
  auto y = OpenStore(b, 1);
  ASSERT_TRUE(x && y);
  for (const char* id : {"job_1", "job_2", "job_3"}) {
    auto jx = (*x)->GetJob(id);
    auto jy = (*y)->GetJob(id);
    ASSERT_TRUE(jx && jy) << id;
    EXPECT_EQ(jx->result_json, jy->result_json);
    EXPECT_EQ(jx->error_json, jy->error_json);
    EXPECT_EQ(jx->finished_at, jy->finished_at);
    EXPECT_EQ(jx->state, jy->state);
    EXPECT_EQ(jx->progress, jy->progress);
    EXPECT_EQ(jx->eta_s, jy->eta_s);
  }
  auto ax = (*x)->GetArtifact("art_1");
  auto ay = (*y)->GetArtifact("art_1");
  ASSERT_TRUE(ax && ay);
  EXPECT_EQ(ax->data, std::string("a\0b\xff", 4));
  EXPECT_EQ(ay->data, ax->data);
}

TEST(StoreMigrate, SqliteToSqliteCopiesEveryDataTableAndChecks) {
  testing::TempDir dir;
  const std::string from = WriteSource(dir);
  const std::string to = dir.File("copy.db");
  auto r = MigrateStore(from, to, {.batch = 2});
  ASSERT_TRUE(r) << r.error().message;
  EXPECT_TRUE(r->ok);
  EXPECT_FALSE(r->resumed);
  std::map<std::string, std::int64_t> rows;
  for (const auto& t : r->tables) {
    rows[t.table] = t.destination_rows;
    EXPECT_TRUE(t.Matches()) << t.table;
    if (t.copied) {
      EXPECT_EQ(t.source_sha256.size(), 64u);
    }
  }
  EXPECT_EQ(rows["jobs"], 3);
  EXPECT_EQ(rows["job_rewards"], 3);
  EXPECT_EQ(rows["artifacts"], 2);
  EXPECT_EQ(rows["tasks"], 3);
  EXPECT_EQ(rows["meta"], 2);
  EXPECT_EQ(rows["workers"], 0);  // live state stays behind
  ExpectServedAlike(from, to);

  // A new task after the copy does not reuse a copied key.
  auto store = OpenStore(to, 1);
  ASSERT_TRUE(store);
  EXPECT_TRUE((*store)->AddTasks("job_3", {{"k", "{}"}}));
}

TEST(StoreMigrate, StoppedRunResumesWithoutDuplicatesAndOtherSourcesAreRefused) {
  testing::TempDir dir;
  const std::string from = WriteSource(dir);
  const std::string to = dir.File("copy.db");
  auto stopped = MigrateStore(from, to, {.batch = 1, .fault_stop_after_batches = 6});
  ASSERT_FALSE(stopped);
  EXPECT_EQ(stopped.error().code, "fault_stop");

  // Another store may not be poured into the half-filled one.
  testing::TempDir other_dir;
  const std::string other = WriteSource(other_dir);
  auto refused = MigrateStore(other, to, {});
  ASSERT_FALSE(refused);
  EXPECT_EQ(refused.error().code, "destination_not_empty");

  auto again = MigrateStore(from, to, {.batch = 1, .fault_stop_after_batches = 4});
  ASSERT_FALSE(again);  // stopped again, further on
  auto done = MigrateStore(from, to, {.batch = 1});
  ASSERT_TRUE(done) << done.error().message;
  EXPECT_TRUE(done->resumed);
  EXPECT_TRUE(done->ok);
  for (const auto& t : done->tables) {
    if (t.copied) {
      EXPECT_EQ(t.source_rows, t.destination_rows) << t.table;
    }
  }

  // Finished: the progress is gone, and the store counts as a full one.
  auto twice = MigrateStore(from, to, {});
  ASSERT_FALSE(twice);
  EXPECT_EQ(twice.error().code, "destination_not_empty");
}

TEST(StoreMigrate, RefusesALockedSourceTheSameStoreAndAMissingOne) {
  testing::TempDir dir;
  const std::string from = WriteSource(dir);
  {
    auto lock = ServerLock::Acquire(from);
    ASSERT_TRUE(lock);
    auto r = MigrateStore(from, dir.File("x.db"), {});
    ASSERT_FALSE(r);
    EXPECT_EQ(r.error().code, "store_locked");
    EXPECT_EQ(r.error().kind, ErrorKind::kConflict);
  }
  auto same = MigrateStore(from, from, {});
  ASSERT_FALSE(same);
  EXPECT_EQ(same.error().code, "same_store");
  auto missing = MigrateStore(dir.File("none.db"), dir.File("y.db"), {});
  ASSERT_FALSE(missing);
  EXPECT_EQ(missing.error().code, "store_missing");
}

TEST(StoreMigrate, SqliteToPostgresAndBackKeepsEveryChecksum) {
  const testing::PgCluster cluster = testing::SharedPgCluster();
  if (cluster.url.empty()) GTEST_SKIP() << "PostgreSQL store tests skipped: " << cluster.unavailable;
  std::string error;
  auto pg = testing::CreatePgDatabase(cluster.url, &error);
  ASSERT_TRUE(pg) << error;
  testing::TempDir dir;
  const std::string from = WriteSource(dir);
  auto there = MigrateStore(from, *pg, {.batch = 2});
  ASSERT_TRUE(there) << there.error().message;
  EXPECT_TRUE(there->ok);
  const std::string back = dir.File("back.db");
  auto home = MigrateStore(*pg, back, {.batch = 2});
  ASSERT_TRUE(home) << home.error().message;
  EXPECT_TRUE(home->ok);
  EXPECT_EQ(Digests(*there, false), Digests(*home, true));
  ExpectServedAlike(from, *pg);
  ExpectServedAlike(from, back);
  {
    // The identity sequences moved past the copied keys: new rows insert.
    auto store = OpenStore(*pg, 1);
    ASSERT_TRUE(store);
    EXPECT_TRUE((*store)->InsertJob(NewJob{"job_4", "rank", "{}", "h4", {}, ""}, 10));
    EXPECT_TRUE((*store)->AddTasks("job_4", {{"k", "{}"}}));
  }
  testing::DropPgDatabase(cluster.url, *pg);
}

TEST(StoreMigrate, CanonicalRowsAreUnambiguous) {
  const ops::TableShape shape{"t", {{"a", ops::ColumnType::kInt}, {"b", ops::ColumnType::kReal},
                                    {"c", ops::ColumnType::kText}, {"d", ops::ColumnType::kBytes}}, {0}};
  ops::Cell i{false, -7, 0, ""}, r{false, 0, 0.1, ""}, t{false, 0, 0, "x;y"}, b{false, 0, 0, std::string("\0", 1)};
  EXPECT_EQ(ops::CanonicalRow(shape, {i, r, t, b}), std::string("I-7;R0.1;T3:x;y;B1:\0;", 21));
  EXPECT_EQ(ops::CanonicalRow(shape, {ops::Cell{}, ops::Cell{}, ops::Cell{}, ops::Cell{}}), "N;N;N;N;");
  ops::Cell empty{false, 0, 0, ""};
  EXPECT_NE(ops::CanonicalRow(shape, {i, r, empty, b}), ops::CanonicalRow(shape, {i, r, ops::Cell{}, b}));
}

}  // namespace
}  // namespace ra::service
