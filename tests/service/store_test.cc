#include <gtest/gtest.h>

#include <atomic>
#include <set>
#include <thread>
#include <vector>

#include <sqlite3.h>

#include "service/store/migrations.h"
#include "service/store/store.h"
#include "service/store/time_util.h"
#include "tests/service/test_util.h"

namespace ra::service {
namespace {

using testing::TempDir;

std::unique_ptr<Store> Open(const TempDir& dir) {
  auto s = OpenSqliteStore(dir.File("t.db"));
  EXPECT_TRUE(s.has_value()) << (s ? "" : s.error().message);
  return std::move(*s);
}

NewJob Job(std::string kind = "rank", std::string config = R"({"a":1})") {
  static int n = 0;
  return NewJob{"job_test" + std::to_string(++n), std::move(kind), std::move(config), "h1", {}, ""};
}

TEST(SqliteStore, CreatesSchemaAtLatestVersionInWalMode) {
  TempDir dir;
  auto store = Open(dir);
  EXPECT_EQ(store->SchemaVersion(), LatestSchemaVersion());
  EXPECT_EQ(store->Backend(), "sqlite");
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(dir.File("t.db").c_str(), &db), SQLITE_OK);
  sqlite3_stmt* st = nullptr;
  sqlite3_prepare_v2(db, "PRAGMA journal_mode", -1, &st, nullptr);
  ASSERT_EQ(sqlite3_step(st), SQLITE_ROW);
  EXPECT_STREQ(reinterpret_cast<const char*>(sqlite3_column_text(st, 0)), "wal");
  sqlite3_finalize(st);
  sqlite3_prepare_v2(db, "SELECT COUNT(*) FROM schema_migrations", -1, &st, nullptr);
  ASSERT_EQ(sqlite3_step(st), SQLITE_ROW);
  EXPECT_EQ(sqlite3_column_int(st, 0), LatestSchemaVersion());
  sqlite3_finalize(st);
  sqlite3_close(db);
}

TEST(SqliteStore, ReopeningKeepsDataAndDoesNotReapplyMigrations) {
  TempDir dir;
  {
    auto store = Open(dir);
    ASSERT_TRUE(store->InsertJob(Job(), 10));
  }
  auto store = Open(dir);
  auto page = store->ListJobs({});
  ASSERT_TRUE(page);
  EXPECT_EQ(page->jobs.size(), 1u);
}

TEST(SqliteStore, RefusesANewerSchema) {
  TempDir dir;
  { Open(dir); }
  sqlite3* db = nullptr;
  sqlite3_open(dir.File("t.db").c_str(), &db);
  sqlite3_exec(db, "INSERT INTO schema_migrations VALUES (999, 'future', 'x')", nullptr, nullptr, nullptr);
  sqlite3_close(db);
  auto again = OpenSqliteStore(dir.File("t.db"));
  ASSERT_FALSE(again);
  EXPECT_EQ(again.error().code, "store_too_new");
}

TEST(SqliteStore, RewardSameNameSameSourceIsIdempotentDifferentSourceConflicts) {
  TempDir dir;
  auto store = Open(dir);
  RewardRecord r{0, "", "r1", "1", "{}", "{}", ""};
  auto a = store->InsertReward(r);
  ASSERT_TRUE(a);
  EXPECT_TRUE(a->created);
  auto b = store->InsertReward(r);
  ASSERT_TRUE(b);
  EXPECT_FALSE(b->created);
  EXPECT_EQ(a->record.id, b->record.id);
  r.source = "2";
  auto c = store->InsertReward(r);
  ASSERT_FALSE(c);
  EXPECT_EQ(c.error().kind, ErrorKind::kConflict);
  ASSERT_TRUE(store->GetReward(a->record.id));
  EXPECT_EQ(store->GetReward("rwd_nope").error().kind, ErrorKind::kNotFound);
}

TEST(SqliteStore, RewardInUseByActiveJobCannotBeDeleted) {
  TempDir dir;
  auto store = Open(dir);
  auto r = store->InsertReward({0, "", "r1", "1", "{}", "{}", ""});
  ASSERT_TRUE(r);
  NewJob j = Job();
  j.reward_ids = {r->record.id};
  ASSERT_TRUE(store->InsertJob(j, 10));
  auto del = store->DeleteReward(r->record.id);
  ASSERT_FALSE(del);
  EXPECT_EQ(del.error().code, "reward_in_use");
  ASSERT_TRUE(store->CancelJob(j.id));
  EXPECT_TRUE(store->DeleteReward(r->record.id));
  EXPECT_EQ(store->DeleteReward(r->record.id).error().kind, ErrorKind::kNotFound);
}

TEST(SqliteStore, QueueLimitIsEnforcedAtInsert) {
  TempDir dir;
  auto store = Open(dir);
  ASSERT_TRUE(store->InsertJob(Job(), 2));
  ASSERT_TRUE(store->InsertJob(Job(), 2));
  auto third = store->InsertJob(Job(), 2);
  ASSERT_FALSE(third);
  EXPECT_EQ(third.error().kind, ErrorKind::kUnavailable);
}

TEST(SqliteStore, ClaimIsFifoAndFinishWritesArtifactsAtomically) {
  TempDir dir;
  auto store = Open(dir);
  auto first = store->InsertJob(Job(), 10);
  auto second = store->InsertJob(Job(), 10);
  ASSERT_TRUE(first && second);
  auto claimed = store->ClaimNextJob();
  ASSERT_TRUE(claimed && claimed->has_value());
  EXPECT_EQ((*claimed)->id, first->id);
  EXPECT_EQ((*claimed)->state, JobState::kRunning);
  EXPECT_EQ((*claimed)->attempts, 1);
  EXPECT_FALSE((*claimed)->started_at.empty());
  auto cancel = store->UpdateProgress(first->id, 0.5, 3.0);
  ASSERT_TRUE(cancel);
  EXPECT_FALSE(*cancel);
  JobOutcome out{JobState::kSucceeded, R"({"ok":true})", "", {}, ""};
  out.artifacts.push_back({"", "", "a.csv", "trajectory", "text/csv", 0, "", "x,y\n1,2\n"});
  ASSERT_TRUE(store->FinishJob(first->id, out));
  auto done = store->GetJob(first->id);
  ASSERT_TRUE(done);
  EXPECT_EQ(done->state, JobState::kSucceeded);
  EXPECT_EQ(done->progress, 1.0);
  EXPECT_EQ(done->result_json, R"({"ok":true})");
  auto arts = store->ListArtifacts(first->id);
  ASSERT_TRUE(arts);
  ASSERT_EQ(arts->size(), 1u);
  EXPECT_TRUE((*arts)[0].data.empty());
  auto art = store->GetArtifact((*arts)[0].id);
  ASSERT_TRUE(art);
  EXPECT_EQ(art->data, "x,y\n1,2\n");
  EXPECT_EQ(art->size, 8);
  // Finishing twice is refused: nothing is written for a job that is not running.
  EXPECT_FALSE(store->FinishJob(first->id, out));
  auto found = store->FindSucceeded("rank", "h1", R"({"a":1})");
  ASSERT_TRUE(found && found->has_value());
  EXPECT_EQ((*found)->id, first->id);
  auto miss = store->FindSucceeded("rank", "h1", R"({"a":2})");
  ASSERT_TRUE(miss);
  EXPECT_FALSE(miss->has_value());
}

TEST(SqliteStore, ConcurrentClaimsNeverHandOutAJobTwice) {
  TempDir dir;
  auto store = Open(dir);
  constexpr int kJobs = 200;
  for (int i = 0; i < kJobs; ++i) ASSERT_TRUE(store->InsertJob(Job(), 1000));
  std::mutex mu;
  std::vector<std::string> ids;
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t) {
    threads.emplace_back([&] {
      for (;;) {
        auto c = store->ClaimNextJob();
        ASSERT_TRUE(c);
        if (!c->has_value()) return;
        std::lock_guard lock(mu);
        ids.push_back((*c)->id);
      }
    });
  }
  for (auto& t : threads) t.join();
  EXPECT_EQ(ids.size(), static_cast<std::size_t>(kJobs));
  EXPECT_EQ(std::set<std::string>(ids.begin(), ids.end()).size(), ids.size());
}

TEST(SqliteStore, CancelQueuedRunningAndFinished) {
  TempDir dir;
  auto store = Open(dir);
  auto a = store->InsertJob(Job(), 10);
  auto b = store->InsertJob(Job(), 10);
  ASSERT_TRUE(a && b);
  auto claimed = store->ClaimNextJob();  // a runs
  ASSERT_TRUE(claimed && claimed->has_value());
  auto cb = store->CancelJob(b->id);
  ASSERT_TRUE(cb);
  EXPECT_EQ(*cb, CancelOutcome::kCancelled);
  EXPECT_EQ(store->GetJob(b->id)->state, JobState::kCancelled);
  auto ca = store->CancelJob(a->id);
  ASSERT_TRUE(ca);
  EXPECT_EQ(*ca, CancelOutcome::kRequested);
  EXPECT_TRUE(*store->UpdateProgress(a->id, 0.1, std::nullopt));
  auto again = store->CancelJob(b->id);
  ASSERT_FALSE(again);
  EXPECT_EQ(again.error().code, "job_finished");
  EXPECT_EQ(store->CancelJob("job_missing").error().kind, ErrorKind::kNotFound);
}

TEST(SqliteStore, RecoverAbandonedRequeuesRunningJobs) {
  TempDir dir;
  std::string running, cancelled;
  {
    auto store = Open(dir);
    running = store->InsertJob(Job(), 10)->id;
    cancelled = store->InsertJob(Job(), 10)->id;
    ASSERT_TRUE(store->ClaimNextJob());
    ASSERT_TRUE(store->ClaimNextJob());
    ASSERT_TRUE(store->CancelJob(cancelled));
  }  // "crash": the process goes away with both running
  auto store = Open(dir);
  auto n = store->RecoverAbandoned();
  ASSERT_TRUE(n);
  EXPECT_EQ(*n, 1);
  EXPECT_EQ(store->GetJob(running)->state, JobState::kQueued);
  EXPECT_EQ(store->GetJob(cancelled)->state, JobState::kCancelled);
  auto reclaimed = store->ClaimNextJob();
  ASSERT_TRUE(reclaimed && reclaimed->has_value());
  EXPECT_EQ((*reclaimed)->attempts, 2);
  EXPECT_EQ(*store->IntegrityCheck(), "ok");
}

TEST(SqliteStore, ListJobsNewestFirstWithFiltersAndPages) {
  TempDir dir;
  auto store = Open(dir);
  for (int i = 0; i < 5; ++i) ASSERT_TRUE(store->InsertJob(Job("rank"), 100));
  for (int i = 0; i < 3; ++i) ASSERT_TRUE(store->InsertJob(Job("mpc"), 100));
  JobFilter f;
  f.limit = 3;
  std::vector<std::string> seen;
  for (;;) {
    auto page = store->ListJobs(f);
    ASSERT_TRUE(page);
    for (auto& j : page->jobs) seen.push_back(j.id);
    if (page->next_before_seq == 0) break;
    f.before_seq = page->next_before_seq;
  }
  ASSERT_EQ(seen.size(), 8u);
  EXPECT_EQ(seen.front(), "job_test" + std::to_string(std::stoi(seen[1].substr(8)) + 1));
  JobFilter mpc;
  mpc.kind = "mpc";
  EXPECT_EQ(store->ListJobs(mpc)->jobs.size(), 3u);
  JobFilter queued;
  queued.state = JobState::kQueued;
  queued.kind = "rank";
  EXPECT_EQ(store->ListJobs(queued)->jobs.size(), 5u);
  auto counts = store->CountJobs();
  ASSERT_TRUE(counts);
  EXPECT_EQ(counts->size(), 2u);
  EXPECT_EQ(*store->CountQueued(), 8);
}

TEST(Rfc3339, TimestampsAreUtcWithMilliseconds) {
  auto s = NowRfc3339();
  ASSERT_EQ(s.size(), 24u);
  EXPECT_EQ(s[10], 'T');
  EXPECT_EQ(s.back(), 'Z');
}

}  // namespace
}  // namespace ra::service
