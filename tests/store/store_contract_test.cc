// The store contract (service/store/store.h), the same cases against both backends:
// SQLite on a temp file and PostgreSQL on a fresh database of the throw-away test
// cluster. "Concurrent claimers" are separate Store objects — separate connections, as
// separate worker processes would have.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <mutex>
#include <set>
#include <thread>
#include <vector>

#include "service/store/migrations.h"
#include "service/store/store.h"
#include "tests/service/test_util.h"
#include "tests/store/store_fixture.h"

namespace ra::service {
namespace {

class StoreContract : public StoreFixture {};

TEST_P(StoreContract, SchemaAtLatestVersionAndReopeningKeepsData) {
  EXPECT_EQ(store_->SchemaVersion(), LatestSchemaVersion());
  EXPECT_EQ(store_->Backend(), GetParam());
  ASSERT_TRUE(store_->InsertJob(Job(), 10));
  store_ = Open();  // migrations are not applied twice
  EXPECT_EQ(store_->ListJobs({})->jobs.size(), 1u);
  EXPECT_EQ(*store_->IntegrityCheck(), "ok");
  EXPECT_TRUE(store_->Ping());
}

TEST_P(StoreContract, RewardsIdempotentByNameAndSourceConflictOtherwiseAndPaged) {
  RewardRecord r{0, "", "r1", "1", "{}", "{}", ""};
  auto a = store_->InsertReward(r);
  ASSERT_TRUE(a);
  EXPECT_TRUE(a->created);
  EXPECT_TRUE(a->record.id.starts_with("rwd_"));
  auto b = store_->InsertReward(r);
  ASSERT_TRUE(b);
  EXPECT_FALSE(b->created);
  EXPECT_EQ(a->record.id, b->record.id);
  r.source = "2";
  auto c = store_->InsertReward(r);
  ASSERT_FALSE(c);
  EXPECT_EQ(c.error().code, "name_taken");
  EXPECT_EQ(store_->GetReward("rwd_nope").error().kind, ErrorKind::kNotFound);
  for (int i = 2; i <= 5; ++i) ASSERT_TRUE(store_->InsertReward({0, "", "r" + std::to_string(i), "1", "{}", "{}", ""}));
  std::vector<std::string> names;
  std::int64_t after = 0;
  for (;;) {
    auto page = store_->ListRewards(2, after);
    ASSERT_TRUE(page);
    for (const auto& rw : page->rewards) names.push_back(rw.name);
    if (page->next_after_seq == 0) break;
    after = page->next_after_seq;
  }
  EXPECT_EQ(names, (std::vector<std::string>{"r1", "r2", "r3", "r4", "r5"}));
}

TEST_P(StoreContract, RewardInUseByActiveJobCannotBeDeleted) {
  auto r = store_->InsertReward({0, "", "r1", "1", "{}", "{}", ""});
  ASSERT_TRUE(r);
  NewJob j = Job();
  j.reward_ids = {r->record.id};
  ASSERT_TRUE(store_->InsertJob(j, 10));
  EXPECT_EQ(store_->DeleteReward(r->record.id).error().code, "reward_in_use");
  ASSERT_TRUE(store_->CancelJob(j.id));
  EXPECT_TRUE(store_->DeleteReward(r->record.id));
  EXPECT_EQ(store_->DeleteReward(r->record.id).error().kind, ErrorKind::kNotFound);
}

TEST_P(StoreContract, QueueLimitIsEnforcedAtInsert) {
  ASSERT_TRUE(store_->InsertJob(Job(), 2));
  ASSERT_TRUE(store_->InsertJob(Job(), 2));
  auto third = store_->InsertJob(Job(), 2);
  ASSERT_FALSE(third);
  EXPECT_EQ(third.error().code, "queue_full");
  EXPECT_EQ(*store_->CountQueued(), 2);
}

TEST_P(StoreContract, ClaimIsFifoFinishWritesArtifactsAndTheCacheFindsIt) {
  auto first = store_->InsertJob(Job(), 10);
  auto second = store_->InsertJob(Job(), 10);
  ASSERT_TRUE(first && second);
  auto claimed = store_->ClaimNextJob();
  ASSERT_TRUE(claimed && claimed->has_value());
  EXPECT_EQ((*claimed)->id, first->id);
  EXPECT_EQ((*claimed)->state, JobState::kRunning);
  EXPECT_EQ((*claimed)->attempts, 1);
  EXPECT_FALSE((*claimed)->started_at.empty());
  // Progress and ETA keep double precision (PostgreSQL's REAL would not).
  ASSERT_FALSE(*store_->UpdateProgress(first->id, 0.123456789012345, 3.25));
  EXPECT_DOUBLE_EQ(store_->GetJob(first->id)->progress, 0.123456789012345);
  EXPECT_EQ(store_->GetJob(first->id)->eta_s, 3.25);
  JobOutcome out{JobState::kSucceeded, R"({"ok":true})", "", {}, ""};
  const std::string bytes("x,y\n\0\xff\x01" "2\n", 9);  // arbitrary bytes survive as they are
  out.artifacts.push_back({"", "", "a.bin", "model", "application/octet-stream", 0, "", bytes});
  ASSERT_TRUE(store_->FinishJob(first->id, out));
  auto done = store_->GetJob(first->id);
  EXPECT_EQ(done->state, JobState::kSucceeded);
  EXPECT_EQ(done->progress, 1.0);
  EXPECT_EQ(done->result_json, R"({"ok":true})");
  EXPECT_FALSE(done->finished_at.empty());
  auto arts = store_->ListArtifacts(first->id);
  ASSERT_TRUE(arts);
  ASSERT_EQ(arts->size(), 1u);
  EXPECT_TRUE((*arts)[0].data.empty());
  auto art = store_->GetArtifact((*arts)[0].id);
  ASSERT_TRUE(art);
  EXPECT_EQ(art->data, bytes);
  EXPECT_EQ(art->size, 9);
  EXPECT_EQ(store_->GetArtifact("art_nope").error().kind, ErrorKind::kNotFound);
  // Streamed downloads: metadata without bytes, then ranges (short at the end, empty past it).
  auto info = store_->GetArtifactInfo((*arts)[0].id);
  ASSERT_TRUE(info);
  EXPECT_EQ(info->size, 9);
  EXPECT_EQ(info->name, "a.bin");
  EXPECT_TRUE(info->data.empty());
  auto range = [&](std::int64_t offset, std::int64_t length) {
    auto r = store_->ReadArtifactRange(info->id, offset, length);
    return r ? *r : "error: " + r.error().message;
  };
  EXPECT_EQ(range(0, 4), bytes.substr(0, 4));
  EXPECT_EQ(range(4, 3), bytes.substr(4, 3));
  EXPECT_EQ(range(7, 100), bytes.substr(7));
  EXPECT_EQ(range(9, 5), "");
  EXPECT_EQ(range(50, 5), "");
  EXPECT_EQ(store_->ReadArtifactRange("art_nope", 0, 5).error().kind, ErrorKind::kNotFound);
  EXPECT_EQ(store_->GetArtifactInfo("art_nope").error().kind, ErrorKind::kNotFound);
  EXPECT_EQ(store_->FinishJob(first->id, out).error().code, "job_not_running");
  auto found = store_->FindSucceeded("rank", "h1", R"({"a":1})");
  ASSERT_TRUE(found && found->has_value());
  EXPECT_EQ((*found)->id, first->id);
  EXPECT_FALSE(store_->FindSucceeded("rank", "h1", R"({"a":2})")->has_value());
  EXPECT_FALSE(store_->FindSucceeded("train", "h1", R"({"a":1})")->has_value());
}

TEST_P(StoreContract, EightConcurrentClaimersNeverShareAJob) {
  constexpr int kJobs = 240, kClaimers = 8;
  for (int i = 0; i < kJobs; ++i) ASSERT_TRUE(store_->InsertJob(Job(), 1000));
  std::vector<std::unique_ptr<Store>> claimers;
  for (int t = 0; t < kClaimers; ++t) claimers.push_back(Open(1));
  std::mutex mu;
  std::vector<std::string> ids;
  std::vector<int> per_claimer(kClaimers, 0);
  std::atomic<int> errors{0};
  std::vector<std::thread> threads;
  for (int t = 0; t < kClaimers; ++t) {
    threads.emplace_back([&, t] {
      const LeaseRequest lease{"w" + std::to_string(t), 30};
      for (;;) {
        auto c = claimers[static_cast<std::size_t>(t)]->ClaimNextJob(lease);
        if (!c) {
          ++errors;
          continue;  // SQLite: a busy writer past the timeout; PostgreSQL: never expected
        }
        if (!c->has_value()) return;
        EXPECT_EQ((*c)->lease_owner, lease.owner);
        std::lock_guard lock(mu);
        ids.push_back((*c)->id);
        ++per_claimer[static_cast<std::size_t>(t)];
      }
    });
  }
  for (auto& t : threads) t.join();
  EXPECT_EQ(errors.load(), 0);
  EXPECT_EQ(ids.size(), static_cast<std::size_t>(kJobs));
  EXPECT_EQ(std::set<std::string>(ids.begin(), ids.end()).size(), ids.size());
  JobFilter running;
  running.state = JobState::kRunning;
  running.limit = 1000;
  EXPECT_EQ(store_->ListJobs(running)->jobs.size(), static_cast<std::size_t>(kJobs));
}

TEST_P(StoreContract, ALapsedLeaseIsRequeuedAndItsOldOwnerFencedOut) {
  auto job = store_->InsertJob(Job(), 10);
  ASSERT_TRUE(job);
  auto claimed = store_->ClaimNextJob(LeaseRequest{"w-old", 0.3});
  ASSERT_TRUE(claimed && claimed->has_value());
  auto renewed = store_->RenewLease(job->id, "w-old", 0.3);
  ASSERT_TRUE(renewed);
  EXPECT_TRUE(renewed->held);
  EXPECT_FALSE(store_->RenewLease(job->id, "w-other", 0.3)->held);
  EXPECT_TRUE(store_->ExpireLeases(3)->empty());  // not lapsed yet
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  auto expired = store_->ExpireLeases(3);
  ASSERT_TRUE(expired);
  ASSERT_EQ(expired->size(), 1u);
  EXPECT_EQ((*expired)[0].job_id, job->id);
  EXPECT_EQ((*expired)[0].owner, "w-old");
  EXPECT_EQ((*expired)[0].state, JobState::kQueued);
  EXPECT_EQ((*expired)[0].crashes, 1);
  auto again = store_->ClaimNextJob(LeaseRequest{"w-new", 30});
  ASSERT_TRUE(again && again->has_value());
  EXPECT_EQ((*again)->attempts, 2);
  EXPECT_EQ((*again)->crashes, 1);
  // The old owner wakes up: its heartbeat and its result are refused.
  EXPECT_FALSE(store_->RenewLease(job->id, "w-old", 30)->held);
  JobOutcome stale{JobState::kSucceeded, R"({"stale":true})", "", {}, "w-old"};
  EXPECT_EQ(store_->FinishJob(job->id, stale).error().code, "job_not_running");
  JobOutcome fresh{JobState::kSucceeded, R"({"fresh":true})", "", {}, "w-new"};
  ASSERT_TRUE(store_->FinishJob(job->id, fresh));
  EXPECT_EQ(store_->GetJob(job->id)->result_json, R"({"fresh":true})");
}

TEST_P(StoreContract, AttemptsRunOutAfterMaxCrashes) {
  auto job = store_->InsertJob(Job(), 10);
  ASSERT_TRUE(job);
  ASSERT_TRUE(store_->ClaimNextJob(LeaseRequest{"w1", 30})->has_value());
  auto first = store_->AbandonLease("w1", "SIGKILL", 2);
  ASSERT_TRUE(first && first->has_value());
  EXPECT_EQ((*first)->state, JobState::kQueued);
  EXPECT_FALSE(store_->AbandonLease("w1", "SIGKILL", 2)->has_value());  // nothing held any more
  ASSERT_TRUE(store_->ClaimNextJob(LeaseRequest{"w2", 30})->has_value());
  auto second = store_->AbandonLease("w2", "SIGSEGV", 2);
  ASSERT_TRUE(second && second->has_value());
  EXPECT_EQ((*second)->state, JobState::kFailed);
  auto failed = store_->GetJob(job->id);
  EXPECT_EQ(failed->state, JobState::kFailed);
  EXPECT_EQ(failed->attempts, 2);
  EXPECT_EQ(failed->crashes, 2);
  EXPECT_NE(failed->error_json.find("crashed 2 times: SIGSEGV"), std::string::npos) << failed->error_json;
  EXPECT_FALSE(store_->ClaimNextJob()->has_value());
}

TEST_P(StoreContract, CancelQueuedRunningAndFinished) {
  auto a = store_->InsertJob(Job(), 10);
  auto b = store_->InsertJob(Job(), 10);
  ASSERT_TRUE(a && b);
  ASSERT_TRUE(store_->ClaimNextJob(LeaseRequest{"w", 30})->has_value());  // a runs
  EXPECT_EQ(*store_->CancelJob(b->id), CancelOutcome::kCancelled);
  EXPECT_EQ(store_->GetJob(b->id)->state, JobState::kCancelled);
  EXPECT_EQ(*store_->CancelJob(a->id), CancelOutcome::kRequested);
  EXPECT_TRUE(*store_->UpdateProgress(a->id, 0.1, std::nullopt));  // the worker learns of it
  EXPECT_TRUE(store_->RenewLease(a->id, "w", 30)->cancel_requested);
  EXPECT_EQ(store_->CancelJob(b->id).error().code, "job_finished");
  EXPECT_EQ(store_->CancelJob("job_missing").error().kind, ErrorKind::kNotFound);
}

TEST_P(StoreContract, RestartRecoversUnleasedRunningJobsAndRequeueIsNotACrash) {
  const std::string running = store_->InsertJob(Job(), 10)->id;
  const std::string cancelled = store_->InsertJob(Job(), 10)->id;
  const std::string requeued = store_->InsertJob(Job(), 10)->id;
  ASSERT_TRUE(store_->ClaimNextJob()->has_value());
  ASSERT_TRUE(store_->ClaimNextJob()->has_value());
  ASSERT_TRUE(store_->ClaimNextJob()->has_value());
  ASSERT_TRUE(store_->CancelJob(cancelled));
  ASSERT_TRUE(store_->RequeueJob(requeued));  // graceful shutdown
  store_ = Open();  // "crash" and restart
  auto n = store_->RecoverAbandoned();
  ASSERT_TRUE(n);
  EXPECT_EQ(*n, 1);
  EXPECT_EQ(store_->GetJob(running)->state, JobState::kQueued);
  EXPECT_EQ(store_->GetJob(running)->crashes, 1);
  EXPECT_EQ(store_->GetJob(cancelled)->state, JobState::kCancelled);
  EXPECT_EQ(store_->GetJob(requeued)->crashes, 0);
  auto reclaimed = store_->ClaimNextJob();
  ASSERT_TRUE(reclaimed && reclaimed->has_value());
  EXPECT_EQ((*reclaimed)->id, running);  // FIFO by insertion, not by requeue time
  EXPECT_EQ((*reclaimed)->attempts, 2);
}

// A live lease belongs to a worker still running the job (a hand-started `rewardaudit
// worker`): a restarting server's recovery leaves it alone, on both backends (PK-6).
TEST_P(StoreContract, RestartLeavesJobsWithALiveLeaseToTheirWorker) {
  const std::string held = store_->InsertJob(Job(), 10)->id;
  const std::string lapsed = store_->InsertJob(Job(), 10)->id;
  const std::string unleased = store_->InsertJob(Job(), 10)->id;
  ASSERT_TRUE(store_->ClaimNextJob(LeaseRequest{"hand-1", 600})->has_value());
  ASSERT_TRUE(store_->ClaimNextJob(LeaseRequest{"gone", 0.001})->has_value());
  ASSERT_TRUE(store_->ClaimNextJob()->has_value());
  std::this_thread::sleep_for(std::chrono::milliseconds(20));  // the 1 ms lease lapses by the clock
  store_ = Open();
  auto n = store_->RecoverAbandoned();
  ASSERT_TRUE(n);
  EXPECT_EQ(*n, 2);
  const auto h = store_->GetJob(held);
  EXPECT_EQ(h->state, JobState::kRunning);
  EXPECT_EQ(h->crashes, 0);
  EXPECT_EQ(h->lease_owner, "hand-1");
  EXPECT_EQ(store_->GetJob(lapsed)->state, JobState::kQueued);
  EXPECT_EQ(store_->GetJob(lapsed)->crashes, 1);
  EXPECT_EQ(store_->GetJob(unleased)->state, JobState::kQueued);
  EXPECT_TRUE(store_->RenewLease(held, "hand-1", 600)->held);  // the hand worker keeps its job
}

TEST_P(StoreContract, ListJobsNewestFirstWithFiltersAndPages) {
  std::vector<std::string> inserted;
  for (int i = 0; i < 5; ++i) inserted.push_back(store_->InsertJob(Job("rank"), 100)->id);
  for (int i = 0; i < 3; ++i) inserted.push_back(store_->InsertJob(Job("mpc"), 100)->id);
  JobFilter f;
  f.limit = 3;
  std::vector<std::string> seen;
  for (;;) {
    auto page = store_->ListJobs(f);
    ASSERT_TRUE(page);
    for (auto& j : page->jobs) seen.push_back(j.id);
    if (page->next_before_seq == 0) break;
    f.before_seq = page->next_before_seq;
  }
  EXPECT_EQ(seen, std::vector<std::string>(inserted.rbegin(), inserted.rend()));
  JobFilter mpc;
  mpc.kind = "mpc";
  EXPECT_EQ(store_->ListJobs(mpc)->jobs.size(), 3u);
  JobFilter queued;
  queued.state = JobState::kQueued;
  queued.kind = "rank";
  EXPECT_EQ(store_->ListJobs(queued)->jobs.size(), 5u);
  EXPECT_EQ(store_->CountJobs()->size(), 2u);
  EXPECT_EQ(*store_->CountQueued(), 8);
}

TEST_P(StoreContract, WebhooksAreDueOnlyOnceTheJobIsFinal) {
  auto job = store_->InsertJob(Job(), 10);
  ASSERT_TRUE(job);
  auto hook = store_->InsertWebhook(job->id, "http://127.0.0.1:9/h");
  ASSERT_TRUE(hook);
  EXPECT_TRUE(store_->DueWebhooks(1LL << 60, 10)->empty());
  ASSERT_TRUE(store_->CancelJob(job->id));
  auto due = store_->DueWebhooks(1LL << 60, 10);
  ASSERT_EQ(due->size(), 1u);
  WebhookRecord w = (*due)[0];
  w.attempts = 1;
  w.last_status = 200;
  w.state = "delivered";
  ASSERT_TRUE(store_->RecordWebhookAttempt(w));
  auto listed = store_->ListWebhooks(job->id);
  ASSERT_EQ(listed->size(), 1u);
  EXPECT_EQ((*listed)[0].state, "delivered");
  EXPECT_FALSE((*listed)[0].delivered_at.empty());
  EXPECT_TRUE(store_->DueWebhooks(1LL << 60, 10)->empty());
}

TEST_P(StoreContract, WorkersAreListedWhileTheirHeartbeatIsFresh) {
  WorkerRecord w{"host-a-1", "host-a", 1, 2, 1, 0.5, "running", "2026-01-01T00:00:00.000Z", "", 0};
  ASSERT_TRUE(store_->PutWorker(w));
  w.running = 2;
  w.state = "draining";
  ASSERT_TRUE(store_->PutWorker(w));  // upsert, not a second row
  ASSERT_TRUE(store_->PutWorker({"host-b-7", "host-b", 7, 1, 0, 0, "running", "2026-01-01T00:00:00.000Z", "", 0}));
  auto live = store_->ListWorkers(10);
  ASSERT_TRUE(live);
  ASSERT_EQ(live->size(), 2u);
  EXPECT_EQ((*live)[0].id, "host-a-1");
  EXPECT_EQ((*live)[0].running, 2);
  EXPECT_EQ((*live)[0].state, "draining");
  EXPECT_FALSE((*live)[0].heartbeat_at.empty());
  EXPECT_LT((*live)[0].heartbeat_age_s, 5);
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  EXPECT_TRUE(store_->ListWorkers(0.1)->empty());  // stale by a 0.1 s window
  ASSERT_TRUE(store_->RemoveWorker("host-a-1"));
  EXPECT_EQ(store_->ListWorkers(10)->size(), 1u);
}

std::vector<NewTask> Tasks(int n) {
  std::vector<NewTask> out;
  for (int i = 0; i < n; ++i) out.push_back({"k" + std::to_string(i), R"({"i":)" + std::to_string(i) + "}"});
  return out;
}

TEST_P(StoreContract, TasksAreAddedOnceClaimedInOrderOnlyWhileTheirJobRunsAndFinishedOnce) {
  auto job = store_->InsertJob(Job(), 10);
  ASSERT_TRUE(job);
  ASSERT_TRUE(store_->AddTasks(job->id, Tasks(3)));
  // Queued job: its tasks wait (its coordinator is not running yet).
  EXPECT_FALSE(store_->ClaimTask({"", "w1", 30, 3})->has_value());
  ASSERT_TRUE(store_->ClaimNextJob(LeaseRequest{"coord", 30})->has_value());
  // Adding the same keys again (a re-run coordinator) keeps what is there.
  ASSERT_TRUE(store_->AddTasks(job->id, Tasks(4)));
  EXPECT_EQ(store_->CountTasks(job->id)->total, 4);
  auto t0 = store_->ClaimTask({"", "w1", 30, 3});
  ASSERT_TRUE(t0 && t0->has_value());
  EXPECT_EQ((*t0)->key, "k0");
  EXPECT_EQ((*t0)->spec_json, R"({"i":0})");
  EXPECT_EQ((*t0)->state, "running");
  EXPECT_EQ((*t0)->attempts, 1);
  auto t1 = store_->ClaimTask({job->id, "w2", 30, 3});
  ASSERT_TRUE(t1 && t1->has_value());
  EXPECT_EQ((*t1)->key, "k1");
  EXPECT_TRUE(store_->RenewTaskLease(job->id, "k0", "w1", 30)->held);
  EXPECT_FALSE(store_->RenewTaskLease(job->id, "k0", "w2", 30)->held);
  ASSERT_TRUE(store_->FinishTask(job->id, "k0", true, R"({"r":0})"));
  ASSERT_TRUE(store_->FinishTask(job->id, "k0", true, R"({"r":"again"})"));  // the first outcome stays
  EXPECT_FALSE(store_->RenewTaskLease(job->id, "k0", "w1", 30)->held);     // done: nothing to renew
  ASSERT_TRUE(store_->FinishTask(job->id, "k1", false, R"({"code":"x","message":"y"})"));
  const TaskCounts c = *store_->CountTasks(job->id);
  EXPECT_EQ(c.total, 4);
  EXPECT_EQ(c.done, 1);
  EXPECT_EQ(c.failed, 1);
  EXPECT_EQ(c.queued, 2);
  auto all = store_->ListTasks(job->id);
  ASSERT_TRUE(all);
  ASSERT_EQ(all->size(), 4u);
  EXPECT_EQ((*all)[0].key, "k0");
  EXPECT_EQ((*all)[0].result_json, R"({"r":0})");
  EXPECT_EQ((*all)[1].state, "failed");
  EXPECT_EQ((*all)[1].error_json, R"({"code":"x","message":"y"})");
  EXPECT_EQ((*all)[3].key, "k3");
  // A cancel request stops the claims, and the running task's holder learns it.
  auto t2 = store_->ClaimTask({"", "w1", 30, 3});
  ASSERT_TRUE(t2 && t2->has_value());
  EXPECT_FALSE(store_->RenewTaskLease(job->id, (*t2)->key, "w1", 30)->cancel_requested);
  EXPECT_EQ(*store_->CancelJob(job->id), CancelOutcome::kRequested);
  EXPECT_TRUE(store_->RenewTaskLease(job->id, (*t2)->key, "w1", 30)->cancel_requested);
  EXPECT_FALSE(store_->ClaimTask({"", "w1", 30, 3})->has_value());
  // Finishing the job removes its tasks.
  ASSERT_TRUE(store_->FinishJob(job->id, JobOutcome{JobState::kCancelled, "", R"({"code":"cancelled"})", {}, ""}));
  EXPECT_EQ(store_->CountTasks(job->id)->total, 0);
}

// A job whose coordinator is lost keeps its tasks while it is re-queued (the next one
// keeps the done ones), and drops them once it fails for good.
TEST_P(StoreContract, AJobFailedByLostLeasesDropsItsTasksARequeuedOneKeepsThem) {
  auto job = store_->InsertJob(Job(), 10);
  ASSERT_TRUE(job);
  ASSERT_TRUE(store_->ClaimNextJob(LeaseRequest{"coord-1", 30})->has_value());
  ASSERT_TRUE(store_->AddTasks(job->id, Tasks(3)));
  auto t = store_->ClaimTask({job->id, "w1", 30, 3});
  ASSERT_TRUE(t && t->has_value());
  ASSERT_TRUE(store_->FinishTask(job->id, (*t)->key, true, "{}"));
  auto first = store_->AbandonLease("coord-1", "worker lost", 2);
  ASSERT_TRUE(first && first->has_value());
  EXPECT_EQ((*first)->state, JobState::kQueued);
  EXPECT_EQ(store_->CountTasks(job->id)->total, 3);
  EXPECT_EQ(store_->CountTasks(job->id)->done, 1);
  ASSERT_TRUE(store_->ClaimNextJob(LeaseRequest{"coord-2", 0.2})->has_value());
  std::this_thread::sleep_for(std::chrono::milliseconds(400));
  auto expired = store_->ExpireLeases(2);
  ASSERT_TRUE(expired);
  ASSERT_EQ(expired->size(), 1u);
  EXPECT_EQ((*expired)[0].state, JobState::kFailed);
  EXPECT_EQ(store_->CountTasks(job->id)->total, 0);
}

TEST_P(StoreContract, EightConcurrentClaimersNeverShareATask) {
  constexpr int kTasks = 240, kClaimers = 8;
  auto a = store_->InsertJob(Job(), 10);
  auto b = store_->InsertJob(Job(), 10);
  ASSERT_TRUE(a && b);
  ASSERT_TRUE(store_->ClaimNextJob(LeaseRequest{"ca", 30})->has_value());
  ASSERT_TRUE(store_->ClaimNextJob(LeaseRequest{"cb", 30})->has_value());
  ASSERT_TRUE(store_->AddTasks(a->id, Tasks(kTasks / 2)));
  ASSERT_TRUE(store_->AddTasks(b->id, Tasks(kTasks / 2)));
  std::vector<std::unique_ptr<Store>> claimers;
  for (int t = 0; t < kClaimers; ++t) claimers.push_back(Open(1));
  std::mutex mu;
  std::vector<std::string> claimed;
  std::atomic<int> errors{0};
  std::vector<std::thread> threads;
  for (int t = 0; t < kClaimers; ++t) {
    threads.emplace_back([&, t] {
      Store& s = *claimers[static_cast<std::size_t>(t)];
      for (;;) {
        auto c = s.ClaimTask({"", "w" + std::to_string(t), 30, 3});
        if (!c) {
          ++errors;
          continue;  // SQLite: a busy writer past the timeout
        }
        if (!c->has_value()) return;
        EXPECT_TRUE(s.FinishTask((*c)->job_id, (*c)->key, true, "{}"));
        std::lock_guard lock(mu);
        claimed.push_back((*c)->job_id + "/" + (*c)->key);
      }
    });
  }
  for (auto& t : threads) t.join();
  EXPECT_EQ(errors.load(), 0);
  EXPECT_EQ(claimed.size(), static_cast<std::size_t>(kTasks));
  EXPECT_EQ(std::set<std::string>(claimed.begin(), claimed.end()).size(), claimed.size());
  EXPECT_EQ(store_->CountTasks(a->id)->done, kTasks / 2);
  EXPECT_EQ(store_->CountTasks(b->id)->done, kTasks / 2);
}

TEST_P(StoreContract, ALapsedTaskLeaseIsClaimedAgainUntilItsAttemptsRunOut) {
  auto job = store_->InsertJob(Job(), 10);
  ASSERT_TRUE(job);
  ASSERT_TRUE(store_->ClaimNextJob(LeaseRequest{"coord", 30})->has_value());
  ASSERT_TRUE(store_->AddTasks(job->id, Tasks(1)));
  ASSERT_TRUE(store_->ClaimTask({"", "w1", 0.2, 2})->has_value());
  EXPECT_FALSE(store_->ClaimTask({"", "w2", 0.2, 2})->has_value());  // held
  std::this_thread::sleep_for(std::chrono::milliseconds(400));
  auto again = store_->ClaimTask({"", "w2", 0.2, 2});  // w1 is gone
  ASSERT_TRUE(again && again->has_value());
  EXPECT_EQ((*again)->owner, "w2");
  EXPECT_EQ((*again)->attempts, 2);
  EXPECT_FALSE(store_->RenewTaskLease(job->id, "k0", "w1", 30)->held);
  std::this_thread::sleep_for(std::chrono::milliseconds(400));
  EXPECT_FALSE(store_->ClaimTask({"", "w3", 0.2, 2})->has_value());  // lost twice: failed
  const TaskCounts c = *store_->CountTasks(job->id);
  EXPECT_EQ(c.failed, 1);
  auto all = store_->ListTasks(job->id);
  ASSERT_TRUE(all && all->size() == 1);
  EXPECT_NE((*all)[0].error_json.find("task_crashed"), std::string::npos) << (*all)[0].error_json;
}

INSTANTIATE_TEST_SUITE_P(Backends, StoreContract, ::testing::Values("sqlite", "postgresql"),
                         [](const auto& info) { return info.param; });

}  // namespace
}  // namespace ra::service
