// Retention (service/store/job_retention.h, retention_gc.h) on both backends: what a
// delete takes with it, what it refuses, which jobs a GC pass picks and in what order,
// (SQLite) that the file gives the space back, and (PostgreSQL) that claims go on while a
// pass holds a batch's locks.
#include <gtest/gtest.h>
#include <sqlite3.h>

#include <chrono>
#include <future>
#include <string>
#include <vector>

#include "service/store/postgres/db.h"
#include "service/store/retention_gc.h"
#include "tests/store/store_fixture.h"

namespace ra::service {
namespace {

class StoreRetention : public StoreFixture {
 protected:
  // A job run to `state` with an artifact of `artifact_bytes` bytes (none when 0).
  std::string Finished(std::int64_t artifact_bytes = 0, NewJob job = Job(),
                       JobState state = JobState::kSucceeded) {
    EXPECT_TRUE(store_->InsertJob(job, 100));
    auto claimed = store_->ClaimNextJob();
    EXPECT_TRUE(claimed && claimed->has_value() && (*claimed)->id == job.id);
    JobOutcome out{state, state == JobState::kSucceeded ? R"({"ok":true})" : "",
                   state == JobState::kSucceeded ? "" : R"({"code":"x"})", {}, ""};
    if (artifact_bytes > 0) {
      out.artifacts.push_back({"", "", "model.radqn", "model", "application/octet-stream", 0, "",
                               std::string(static_cast<std::size_t>(artifact_bytes), 'm')});
    }
    EXPECT_TRUE(store_->FinishJob(job.id, out));
    return job.id;
  }

  std::int64_t Rows(const StoreStats& s, const std::string& table) {
    for (const auto& t : s.rows) {
      if (t.table == table) return t.rows;
    }
    ADD_FAILURE() << "no row count for " << table;
    return -1;
  }

  std::vector<std::string> Ids(const std::vector<GcCandidate>& list) {
    std::vector<std::string> out;
    for (const auto& c : list) out.push_back(c.id);
    return out;
  }
};

TEST_P(StoreRetention, DeleteTakesArtifactsWebhooksAndRewardLinksWithIt) {
  auto reward = store_->InsertReward({0, "", "r1", "1", "{}", "{}", ""});
  ASSERT_TRUE(reward);
  NewJob job = Job();
  job.reward_ids = {reward->record.id};
  ASSERT_TRUE(store_->InsertJob(job, 10));
  ASSERT_TRUE(store_->InsertWebhook(job.id, "http://127.0.0.1:9/h"));
  ASSERT_TRUE(store_->ClaimNextJob(LeaseRequest{"coord", 30})->has_value());
  ASSERT_TRUE(store_->AddTasks(job.id, {{"k0", R"({"i":0})"}, {"k1", R"({"i":1})"}}));
  JobOutcome out{JobState::kSucceeded, "{}", "", {}, ""};
  out.artifacts.push_back({"", "", "model.radqn", "model", "application/octet-stream", 0, "", "weights"});
  ASSERT_TRUE(store_->FinishJob(job.id, out));
  const std::string artifact = (*store_->ListArtifacts(job.id))[0].id;
  const std::string other = Finished(10);  // stays
  auto before = store_->Stats();
  ASSERT_TRUE(before);
  EXPECT_EQ(Rows(*before, "jobs"), 2);
  EXPECT_EQ(Rows(*before, "artifacts"), 2);
  EXPECT_EQ(Rows(*before, "tasks"), 0);  // merged into the result when the job finished
  EXPECT_EQ(Rows(*before, "webhooks"), 1);
  EXPECT_EQ(Rows(*before, "job_rewards"), 1);

  ASSERT_TRUE(store_->DeleteJob(job.id));
  EXPECT_EQ(store_->GetJob(job.id).error().kind, ErrorKind::kNotFound);
  EXPECT_EQ(store_->GetArtifactInfo(artifact).error().kind, ErrorKind::kNotFound);
  EXPECT_TRUE(store_->ListTasks(job.id)->empty());
  EXPECT_TRUE(store_->ListWebhooks(job.id)->empty());
  auto after = store_->Stats();
  ASSERT_TRUE(after);
  EXPECT_EQ(Rows(*after, "jobs"), 1);
  EXPECT_EQ(Rows(*after, "artifacts"), 1);
  EXPECT_EQ(Rows(*after, "tasks"), 0);
  EXPECT_EQ(Rows(*after, "webhooks"), 0);
  EXPECT_EQ(Rows(*after, "job_rewards"), 0);
  EXPECT_EQ(Rows(*after, "rewards"), 1);  // rewards are not the job's: DELETE /v1/rewards/{id}
  EXPECT_TRUE(store_->GetJob(other));
  EXPECT_EQ(store_->DeleteJob(job.id).error().kind, ErrorKind::kNotFound);
}

TEST_P(StoreRetention, QueuedAndRunningJobsAreRefusedUntilCancelled) {
  NewJob running = Job(), queued = Job();
  ASSERT_TRUE(store_->InsertJob(running, 10));
  ASSERT_TRUE(store_->InsertJob(queued, 10));
  ASSERT_TRUE(store_->ClaimNextJob()->has_value());
  for (const auto& id : {running.id, queued.id}) {
    auto refused = store_->DeleteJob(id);
    ASSERT_FALSE(refused);
    EXPECT_EQ(refused.error().code, "job_active");
    EXPECT_EQ(refused.error().kind, ErrorKind::kConflict);
    EXPECT_NE(refused.error().message.find("cancel it first"), std::string::npos) << refused.error().message;
  }
  EXPECT_TRUE(store_->GcCandidates(0, 10)->empty());
  ASSERT_TRUE(store_->CancelJob(queued.id));
  EXPECT_TRUE(store_->DeleteJob(queued.id));
  EXPECT_TRUE(store_->GetJob(running.id));
}

TEST_P(StoreRetention, APinKeepsAJobUntilUnpinned) {
  const std::string id = Finished();
  auto pinned = store_->SetPinned(id, true);
  ASSERT_TRUE(pinned);
  EXPECT_TRUE(pinned->pinned);
  EXPECT_TRUE(store_->GetJob(id)->pinned);
  EXPECT_EQ(store_->DeleteJob(id).error().code, "job_pinned");
  EXPECT_TRUE(store_->GcCandidates(0, 10)->empty());
  EXPECT_TRUE(store_->DeleteJobs({id})->empty());
  auto unpinned = store_->SetPinned(id, false);
  ASSERT_TRUE(unpinned);
  EXPECT_FALSE(unpinned->pinned);
  EXPECT_EQ(Ids(*store_->GcCandidates(0, 10)), std::vector<std::string>{id});
  EXPECT_TRUE(store_->DeleteJob(id));
  EXPECT_EQ(store_->SetPinned(id, true).error().kind, ErrorKind::kNotFound);
}

TEST_P(StoreRetention, AJobALaterJobBuildsOnIsKeptUntilThatOneIsGone) {
  const std::string rank = Finished();
  NewJob train = Job("train", R"({"from_job":")" + rank + R"("})");
  train.from_job = rank;
  const std::string trained = Finished(100, train);
  auto refused = store_->DeleteJob(rank);
  ASSERT_FALSE(refused);
  EXPECT_EQ(refused.error().code, "job_in_use");
  EXPECT_NE(refused.error().message.find(trained), std::string::npos) << refused.error().message;
  EXPECT_EQ(Ids(*store_->GcCandidates(0, 10)), std::vector<std::string>{trained});
  ASSERT_TRUE(store_->DeleteJob(trained));
  EXPECT_TRUE(store_->DeleteJob(rank));
}

TEST_P(StoreRetention, GcDeletesOldestFirstUntilUnderTheSizeLimitAndADryRunDeletesNothing) {
  constexpr std::int64_t kArtifact = 400 * 1024;
  const std::string pinned = Finished(kArtifact);
  ASSERT_TRUE(store_->SetPinned(pinned, true));
  const std::string a = Finished(kArtifact), b = Finished(kArtifact, Job(), JobState::kFailed);
  const std::string c = Finished(kArtifact);
  NewJob active = Job();
  ASSERT_TRUE(store_->InsertJob(active, 10));
  auto candidates = store_->GcCandidates(0, 10);
  ASSERT_TRUE(candidates);
  EXPECT_EQ(Ids(*candidates), (std::vector<std::string>{a, b, c}));
  for (const auto& cand : *candidates) EXPECT_GE(cand.bytes, kArtifact);
  EXPECT_EQ(Ids(*store_->GcCandidates((*candidates)[0].seq, 1)), std::vector<std::string>{b});  // paged
  const std::int64_t held = *store_->DataBytes();
  EXPECT_GE(held, 4 * kArtifact);

  // 4 × 400 KiB held, 1 MiB allowed: the oldest unpinned ones go until the rest fits
  // (a: 1200 KiB left, b: 800 KiB); c (the newest) and the pinned one stay.
  GcOptions options{.policy = {.max_age_days = 0, .max_store_mb = 1}, .dry_run = true, .batch = 1};
  auto dry = RunGc(*store_, options);
  ASSERT_TRUE(dry) << dry.error().message;
  EXPECT_EQ(Ids(dry->deleted), (std::vector<std::string>{a, b}));
  EXPECT_EQ(store_->GcCandidates(0, 10)->size(), 3u);  // nothing deleted
  EXPECT_EQ(store_->Stats()->gc_deleted_total, 0);     // nor recorded

  options.dry_run = false;
  auto real = RunGc(*store_, options);
  ASSERT_TRUE(real) << real.error().message;
  EXPECT_EQ(Ids(real->deleted), (std::vector<std::string>{a, b}));
  EXPECT_EQ(real->freed_bytes, held - *store_->DataBytes());
  EXPECT_EQ(Ids(*store_->GcCandidates(0, 10)), std::vector<std::string>{c});
  EXPECT_TRUE(store_->GetJob(pinned));
  EXPECT_TRUE(store_->GetJob(active.id));
  auto stats = store_->Stats();
  EXPECT_EQ(stats->gc_deleted_total, 2);
  EXPECT_GT(stats->last_gc_ms, 0);
}

TEST_P(StoreRetention, GcByAgeTakesOnlyJobsFinishedBeforeTheCutoff) {
  const std::string old_job = Finished(), kept = Finished();
  ASSERT_TRUE(store_->SetPinned(kept, true));
  GcOptions options{.policy = {.max_age_days = 1, .max_store_mb = 0}};
  auto now = RunGc(*store_, options);
  ASSERT_TRUE(now);
  EXPECT_TRUE(now->deleted.empty());  // both finished just now
  options.now = std::chrono::system_clock::now() + std::chrono::hours(49);
  auto later = RunGc(*store_, options);
  ASSERT_TRUE(later);
  EXPECT_EQ(Ids(later->deleted), std::vector<std::string>{old_job});
  EXPECT_TRUE(store_->GetJob(kept));
  EXPECT_EQ(store_->Stats()->gc_deleted_total, 1);
}

TEST_P(StoreRetention, SqliteGivesTheDeletedJobsSpaceBack) {
  if (GetParam() != "sqlite") GTEST_SKIP() << "PostgreSQL reuses freed space; its files do not shrink";
  const std::string big = Finished(4 << 20);
  Finished(1000);
  auto before = store_->Stats();
  ASSERT_TRUE(before);
  EXPECT_GT(before->disk_bytes, 4 << 20);
  ASSERT_TRUE(store_->DeleteJob(big));
  EXPECT_GT(store_->Stats()->free_bytes, 3 << 20);  // freed pages, still inside the file
  ASSERT_TRUE(store_->ReclaimSpace(false));
  auto after = store_->Stats();
  ASSERT_TRUE(after);
  EXPECT_LT(after->disk_bytes, before->disk_bytes - (3 << 20));
  EXPECT_EQ(after->free_bytes, 0);
}

TEST_P(StoreRetention, ASqliteStoreMadeWithoutAutoVacuumShrinksOnlyOnceRewritten) {
  if (GetParam() != "sqlite") GTEST_SKIP() << "SQLite's auto_vacuum";
  store_.reset();
  const std::string old_file = dir_.File("old.db");
  sqlite3* raw = nullptr;
  ASSERT_EQ(sqlite3_open(old_file.c_str(), &raw), SQLITE_OK);
  // A table before the store's own: what a store made before incremental vacuum looks like.
  ASSERT_EQ(sqlite3_exec(raw, "PRAGMA auto_vacuum = NONE; CREATE TABLE older (x INTEGER);", nullptr, nullptr, nullptr),
            SQLITE_OK);
  sqlite3_close(raw);
  auto opened = OpenStore(old_file, 1);
  ASSERT_TRUE(opened) << opened.error().message;
  store_ = std::move(*opened);
  const std::string big = Finished(4 << 20);
  const std::int64_t full = store_->Stats()->disk_bytes;
  ASSERT_TRUE(store_->DeleteJob(big));
  ASSERT_TRUE(store_->ReclaimSpace(false));
  EXPECT_EQ(store_->Stats()->disk_bytes, full);  // pages kept for reuse, the file as large
  EXPECT_GT(store_->Stats()->free_bytes, 3 << 20);
  ASSERT_TRUE(store_->ReclaimSpace(true));
  EXPECT_LT(store_->Stats()->disk_bytes, full - (3 << 20));
  EXPECT_EQ(store_->Stats()->free_bytes, 0);
}

// docs/operations.md, "PostgreSQL: batches that do not block claims". The test's own
// transaction locks one job of the pass's second batch, so the pass stops inside that
// batch — the first batch committed, half of the second deleted, its transaction open and
// its locks held — for as long as the test wants; meanwhile a worker claims a queued job
// and a task and renews a lease, each within a deadline. Then the lock goes and the pass
// ends, having deleted every finished job and nothing else.
TEST_P(StoreRetention, ClaimsAndLeasesGoOnWhileAGcBatchHoldsItsLocks) {
  if (GetParam() != "postgresql") GTEST_SKIP() << "SQLite has one writer: a claim waits for the batch's transaction";
  constexpr int kFinished = 250, kBatch = 100, kBlockedAt = kBatch + kBatch / 2;
  std::vector<std::string> finished;
  for (int i = 0; i < kFinished; ++i) finished.push_back(Finished(2048));
  NewJob coordinated = Job(), queued = Job();
  ASSERT_TRUE(store_->InsertJob(coordinated, 10));
  ASSERT_TRUE(store_->ClaimNextJob(LeaseRequest{"coord", 30})->has_value());
  ASSERT_TRUE(store_->AddTasks(coordinated.id, {{"k0", R"({"i":0})"}, {"k1", R"({"i":1})"}}));
  ASSERT_TRUE(store_->InsertJob(queued, 10));

  auto gc_store = Open(), worker = Open();
  ASSERT_TRUE(gc_store && worker);
  auto blocker = pg::Connection::Open(db_);
  ASSERT_TRUE(blocker) << blocker.error().message;
  auto observer = pg::Connection::Open(db_);
  ASSERT_TRUE(observer) << observer.error().message;
  const std::string blocker_pid = (*(*blocker)->Exec("SELECT pg_backend_pid()::TEXT")).Text(0, 0);
  ASSERT_TRUE((*blocker)->Exec("BEGIN"));
  ASSERT_TRUE((*blocker)->Exec("SELECT id FROM jobs WHERE id = $1 FOR UPDATE", {pg::Text(finished[kBlockedAt])}));

  GcOptions options{.policy = {.max_age_days = 1, .max_store_mb = 0}, .batch = kBatch};
  options.now = std::chrono::system_clock::now() + std::chrono::hours(49);
  auto pass = std::async(std::launch::async, [&] { return RunGc(*gc_store, options); });
  // Whatever fails below, the lock goes before `pass` is waited for (its destructor waits).
  struct Release {
    pg::Connection& c;
    ~Release() { (void)c.Exec("ROLLBACK"); }
  } release{**blocker};
  // The pass waits on the test's lock: it is inside the second batch.
  const auto waits_on_blocker = [&] {
    auto q = (*observer)->Exec("SELECT COUNT(*) FROM pg_stat_activity WHERE datname = current_database()"
                               " AND $1::INT = ANY(pg_blocking_pids(pid))",
                               {pg::Text(blocker_pid)});
    return q && q->Int(0, 0) == 1;
  };
  const bool blocked = testing::WaitUntil(waits_on_blocker, std::chrono::seconds(60));
  // Seen from outside: the first batch is gone, the second's deletes are not committed.
  const std::int64_t visible = blocked ? (*(*observer)->Exec("SELECT COUNT(*) FROM jobs")).Int(0, 0) : -1;

  auto claims = std::async(std::launch::async, [&] {
    auto job = worker->ClaimNextJob(LeaseRequest{"worker", 30});
    auto task = worker->ClaimTask({"", "worker", 30, 3});
    auto lease = worker->RenewLease(coordinated.id, "coord", 30);
    return std::tuple{std::move(job), std::move(task), std::move(lease)};
  });
  const bool claimed_in_time = claims.wait_for(std::chrono::seconds(10)) == std::future_status::ready;
  // Still mid-batch when the claims returned (checked before the lock goes).
  const bool still_blocked = waits_on_blocker();
  ASSERT_TRUE((*blocker)->Exec("ROLLBACK"));
  ASSERT_TRUE(blocked) << "the GC pass never waited on the test's lock";
  EXPECT_EQ(visible, kFinished + 2 - kBatch);
  EXPECT_TRUE(claimed_in_time) << "a claim waited for the GC batch's transaction";
  EXPECT_TRUE(still_blocked);
  auto [job, task, lease] = claims.get();
  ASSERT_TRUE(job && job->has_value()) << (job ? "no job" : job.error().message);
  EXPECT_EQ((*job)->id, queued.id);
  ASSERT_TRUE(task && task->has_value()) << (task ? "no task" : task.error().message);
  EXPECT_EQ((*task)->job_id, coordinated.id);
  ASSERT_TRUE(lease);
  EXPECT_TRUE(lease->held);

  auto report = pass.get();
  ASSERT_TRUE(report) << report.error().message;
  EXPECT_EQ(Ids(report->deleted), finished);
  EXPECT_TRUE(store_->GetJob(coordinated.id));
  EXPECT_TRUE(store_->GetJob(queued.id));
  EXPECT_EQ(store_->CountTasks(coordinated.id)->total, 2);
  EXPECT_EQ(Rows(*store_->Stats(), "jobs"), 2);
}

INSTANTIATE_TEST_SUITE_P(Backends, StoreRetention, ::testing::Values("sqlite", "postgresql"),
                         [](const auto& info) { return info.param; });

}  // namespace
}  // namespace ra::service
