// What only the PostgreSQL backend has: URLs, connection errors, a database restart
// under an open store, and servers and workers migrating one fresh database at once.
#include <gtest/gtest.h>

#include <thread>
#include <vector>

#include "service/store/migrations.h"
#include "service/store/store.h"
#include "tests/service/test_util.h"
#include "tests/store/pg_test_db.h"

namespace ra::service {
namespace {

TEST(StoreUrl, SchemeSelectsTheBackend) {
  EXPECT_TRUE(IsPostgresUrl("postgresql://ra@127.0.0.1:5432/db"));
  EXPECT_TRUE(IsPostgresUrl("postgres://ra@db/x"));
  EXPECT_FALSE(IsPostgresUrl("rewardaudit.db"));
  EXPECT_FALSE(IsPostgresUrl("/var/lib/ra/postgresql.db"));
  auto other = OpenStore("mysql://root@localhost/db", 1);
  ASSERT_FALSE(other);
  EXPECT_EQ(other.error().code, "bad_store_url");
}

TEST(StoreUrl, LogsNeverShowAPassword) {
  EXPECT_EQ(RedactedStore("postgresql://ra:s3cret@db:5432/x"), "postgresql://ra:***@db:5432/x");
  EXPECT_EQ(RedactedStore("postgresql://ra@db:5432/x"), "postgresql://ra@db:5432/x");
  EXPECT_EQ(RedactedStore("runs/rewardaudit.db"), "runs/rewardaudit.db");
}

TEST(PostgresStore, AMalformedUrlIsABadUrl) {
  auto s = OpenStore("postgresql://ra@127.0.0.1:notaport/db", 1);
  ASSERT_FALSE(s);
  EXPECT_EQ(s.error().code, "bad_store_url") << s.error().message;
  EXPECT_NE(s.error().message.find("PostgreSQL"), std::string::npos);
}

TEST(PostgresStore, NoServerListeningIsUnreachable) {
  // Port 1 on loopback: nothing listens there, the refusal is immediate.
  auto s = OpenStore("postgresql://ra@127.0.0.1:1/rewardaudit", 1);
  ASSERT_FALSE(s);
  EXPECT_EQ(s.error().code, "store_unreachable") << s.error().message;
  EXPECT_EQ(s.error().kind, ErrorKind::kUnavailable);
}

TEST(PostgresStore, ConcurrentOpenersMigrateAFreshDatabaseOnce) {
  const testing::PgCluster cluster = testing::SharedPgCluster();
  if (cluster.url.empty()) GTEST_SKIP() << "PostgreSQL store tests skipped: " << cluster.unavailable;
  std::string error;
  auto db = testing::CreatePgDatabase(cluster.url, &error);
  ASSERT_TRUE(db) << error;
  std::vector<std::thread> threads;
  std::atomic<int> ok{0};
  for (int i = 0; i < 6; ++i) {
    threads.emplace_back([&] {
      auto s = OpenStore(*db, 1);
      if (s && (*s)->SchemaVersion() == LatestSchemaVersion()) ++ok;
    });
  }
  for (auto& t : threads) t.join();
  EXPECT_EQ(ok.load(), 6);
  testing::DropPgDatabase(cluster.url, *db);
}

// A cluster of its own: restarting the shared one would break the tests running beside.
TEST(PostgresStore, AnOpenStoreReconnectsAfterTheDatabaseRestarts) {
  testing::TempDir state;
  ASSERT_EQ(testing::PgClusterScript("start", state.path().string()), 0);
  const testing::PgCluster cluster = testing::ReadPgCluster(state.path().string());
  if (cluster.url.empty()) GTEST_SKIP() << "PostgreSQL store tests skipped: " << cluster.unavailable;
  auto store = OpenStore(cluster.url, 2);
  ASSERT_TRUE(store) << store.error().message;
  auto job = (*store)->InsertJob({"job_restart1", "rank", "{}", "h", {}, ""}, 10);
  ASSERT_TRUE(job);
  ASSERT_TRUE((*store)->ClaimNextJob(LeaseRequest{"w", 60})->has_value());
  ASSERT_EQ(testing::PgClusterScript("restart", state.path().string()), 0);
  // Every pooled connection is dead now; each call reconnects and goes through.
  for (int i = 0; i < 4; ++i) {
    auto renewed = (*store)->RenewLease(job->id, "w", 60);
    ASSERT_TRUE(renewed) << renewed.error().message;
    EXPECT_TRUE(renewed->held);
  }
  ASSERT_TRUE((*store)->FinishJob(job->id, {JobState::kSucceeded, "{}", "", {}, "w"}));
  EXPECT_EQ((*store)->GetJob(job->id)->state, JobState::kSucceeded);
  store->reset();
  testing::PgClusterScript("stop", state.path().string());
}

}  // namespace
}  // namespace ra::service
