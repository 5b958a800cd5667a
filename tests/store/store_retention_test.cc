// Retention (service/store/job_retention.h, retention_gc.h) on both backends: what a
// delete takes with it, what it refuses, which jobs a GC pass picks and in what order,
// and (SQLite) that the file gives the space back.
#include <gtest/gtest.h>
#include <sqlite3.h>

#include <chrono>
#include <string>
#include <vector>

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

INSTANTIATE_TEST_SUITE_P(Backends, StoreRetention, ::testing::Values("sqlite", "postgresql"),
                         [](const auto& info) { return info.param; });

}  // namespace
}  // namespace ra::service
