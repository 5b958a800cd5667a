// Upgrades at open (docs/operations.md, "Upgrades"), in both dialects, from each committed
// fixture store of an older schema (tests/fixtures/store/schema-vN.db). SQLite: the fixture
// file opened by this build. PostgreSQL: a database built to version N by the first N steps
// of the PostgreSQL dialect and filled with the fixture's rows, then opened by this build.
// Either way the store reaches the current version and holds every job, result, reward and
// artifact the fixture holds.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "service/ops/migrate_table.h"
#include "service/store/migrations.h"
#include "service/store/postgres/db.h"
#include "service/store/postgres/migrations.h"
#include "service/store/store.h"
#include "tests/service/test_util.h"
#include "tests/store/pg_test_db.h"

namespace ra::service {
namespace {

std::string Fixture(int version) {
  return std::string(RA_SOURCE_DIR) + "/tests/fixtures/store/schema-v" + std::to_string(version) + ".db";
}

// A copy of the fixture: opening a store migrates it, and the committed file stays as it is.
std::string CopyOf(int version, const testing::TempDir& dir, const std::string& name) {
  const std::string path = dir.File(name);
  std::filesystem::copy_file(Fixture(version), path);
  return path;
}

// Every job, its result and artifacts, and every reward of `a` are in `b` alike.
void ExpectSameContents(Store& a, Store& b, const std::string& what) {
  auto ja = a.ListJobs({.state = std::nullopt, .kind = "", .limit = 100, .before_seq = 0});
  auto jb = b.ListJobs({.state = std::nullopt, .kind = "", .limit = 100, .before_seq = 0});
  ASSERT_TRUE(ja && jb) << what;
  ASSERT_EQ(ja->jobs.size(), jb->jobs.size()) << what;
  ASSERT_EQ(ja->jobs.size(), 3u) << what;  // rank, gate, train
  for (const JobRecord& listed : ja->jobs) {
    auto x = a.GetJob(listed.id);
    auto y = b.GetJob(listed.id);
    ASSERT_TRUE(x && y) << what << " " << listed.id;
    EXPECT_EQ(x->state, JobState::kSucceeded) << what;
    EXPECT_FALSE(x->result_json.empty()) << what;
    EXPECT_EQ(x->result_json, y->result_json) << what << " " << listed.id;
    EXPECT_EQ(x->config_json, y->config_json) << what;
    EXPECT_EQ(x->finished_at, y->finished_at) << what;
    EXPECT_EQ(x->attempts, y->attempts) << what;
    auto aa = a.ListArtifacts(listed.id);
    auto ab = b.ListArtifacts(listed.id);
    ASSERT_TRUE(aa && ab) << what;
    ASSERT_EQ(aa->size(), ab->size()) << what << " " << listed.id;
    EXPECT_FALSE(aa->empty()) << what;
    for (std::size_t i = 0; i < aa->size(); ++i) {
      EXPECT_EQ((*aa)[i].name, (*ab)[i].name) << what;
      auto da = a.GetArtifact((*aa)[i].id);
      auto db = b.GetArtifact((*ab)[i].id);
      ASSERT_TRUE(da && db) << what;
      EXPECT_EQ(da->data, db->data) << what << " " << (*aa)[i].name;
      EXPECT_EQ(static_cast<std::int64_t>(da->data.size()), (*aa)[i].size) << what;
    }
  }
  auto ra = a.ListRewards(100, 0);
  auto rb = b.ListRewards(100, 0);
  ASSERT_TRUE(ra && rb) << what;
  ASSERT_EQ(ra->rewards.size(), rb->rewards.size()) << what;
  for (std::size_t i = 0; i < ra->rewards.size(); ++i) EXPECT_EQ(ra->rewards[i].source, rb->rewards[i].source) << what;
}

TEST(StoreUpgrade, EveryReleasedSchemaHasAFixture) {
  for (int v = 1; v <= LatestSchemaVersion(); ++v) {
    EXPECT_TRUE(std::filesystem::exists(Fixture(v)))
        << "no fixture for schema version " << v << ": run tests/fixtures/store/make-fixtures.sh BUILD_DIR";
  }
}

TEST(StoreUpgrade, EverySqliteFixtureOpensMigratesAndHoldsItsJobs) {
  testing::TempDir dir;
  auto current = OpenStore(CopyOf(LatestSchemaVersion(), dir, "current.db"), 1);
  ASSERT_TRUE(current) << current.error().message;
  for (int v = 1; v < LatestSchemaVersion(); ++v) {
    auto old = OpenStore(CopyOf(v, dir, "v" + std::to_string(v) + ".db"), 1);
    ASSERT_TRUE(old) << "schema-v" << v << ".db: " << old.error().message;
    EXPECT_EQ((*old)->SchemaVersion(), LatestSchemaVersion());
    EXPECT_EQ(*(*old)->IntegrityCheck(), "ok");
    ExpectSameContents(**current, **old, "schema-v" + std::to_string(v) + ".db");
  }
}

// The fixture's rows, as far as version `v` has tables for them, into `url` (at version v).
void Fill(const std::string& fixture, const std::string& url) {
  auto src = ops::OpenSqliteEndpoint(fixture, /*create=*/false);
  auto dst = ops::OpenPostgresEndpoint(url);
  ASSERT_TRUE(src && dst);
  ASSERT_TRUE((*dst)->CreateProgress());
  for (const std::string& table : SchemaTables()) {
    auto shape = (*src)->Shape(table);
    if (!shape) continue;  // not yet at this version
    auto target = (*dst)->Shape(table);
    ASSERT_TRUE(target) << table;
    auto rows = (*src)->Read(*target, {}, 1000);
    ASSERT_TRUE(rows) << rows.error().message;
    ASSERT_TRUE((*dst)->Write(*target, *rows, "fill", table));
    ASSERT_TRUE((*dst)->AfterTable(*target));
  }
  ASSERT_TRUE((*dst)->DropProgress());
}

TEST(StoreUpgrade, PostgresStoresOfEveryOlderSchemaMigrateAtOpen) {
  const testing::PgCluster cluster = testing::SharedPgCluster();
  if (cluster.url.empty()) GTEST_SKIP() << "PostgreSQL store tests skipped: " << cluster.unavailable;
  testing::TempDir dir;
  auto current = OpenStore(CopyOf(LatestSchemaVersion(), dir, "current.db"), 1);
  ASSERT_TRUE(current) << current.error().message;
  for (int v = 1; v < LatestSchemaVersion(); ++v) {
    std::string error;
    auto url = testing::CreatePgDatabase(cluster.url, &error);
    ASSERT_TRUE(url) << error;
    {
      auto conn = pg::Connection::Open(*url);
      ASSERT_TRUE(conn);
      auto reached = pg::ApplyMigrationsUpTo(**conn, v);
      ASSERT_TRUE(reached && *reached == v) << "version " << v;
    }
    Fill(CopyOf(v, dir, "pg-v" + std::to_string(v) + ".db"), *url);
    {
      auto old = OpenStore(*url, 1);
      ASSERT_TRUE(old) << "PostgreSQL at version " << v << ": " << old.error().message;
      EXPECT_EQ((*old)->SchemaVersion(), LatestSchemaVersion());
      ExpectSameContents(**current, **old, "PostgreSQL from version " + std::to_string(v));
    }
    testing::DropPgDatabase(cluster.url, *url);
  }
}

}  // namespace
}  // namespace ra::service
