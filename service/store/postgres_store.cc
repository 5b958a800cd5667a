// Store on a shared PostgreSQL database (the scale-out backend; docs/scale-out.md). The
// same semantics as sqlite_store.cc, with two differences a shared database needs:
//  * claims take the oldest queued job with `FOR UPDATE SKIP LOCKED`, so concurrent
//    claimers on any host skip each other's row instead of queueing behind its lock;
//  * leases are judged by the database's clock, and start-up recovery (RecoverAbandoned)
//    touches only running jobs whose lease is absent or expired — other hosts' workers
//    may be running the rest right now.
// A statement that fails because the connection dropped (database restart) is retried
// once on a reconnected connection; if the database is still down the caller gets
// kUnavailable and retries later (workers do, every second).
#include <algorithm>
#include <limits>
#include <string>

#include <nlohmann/json.hpp>

#include "common/check.h"
#include "service/store/ids.h"
#include "service/store/postgres_db.h"
#include "service/store/migrations.h"
#include "service/store/postgres_migrations.h"
#include "service/store/postgres_tables.h"
#include "service/store/postgres_tasks.h"
#include "service/store/store.h"
#include "service/store/time_util.h"

namespace ra::service {
namespace {

using pg::Connection;
using pg::Int;
using pg::Rows;
using pg::Text;
using pg::TextOrNull;
using pg::Transaction;

constexpr const char* kJobColumns =
    "seq, id, kind, state, progress, eta_s, created_at, started_at, finished_at, config, "
    "config_hash, result, error, attempts, cancel_requested, crashes, lease_owner";
constexpr const char* kRewardColumns = "seq, id, name, source, params, spec, created_at";
// Serialises InsertJob's "is the queue full?" check with its insert across processes.
constexpr std::int64_t kInsertJobLock = 0x7261'6a6f'6273;

#define RA_PG_TRY(var, expr)                          \
  auto var = (expr);                                  \
  if (!var) return std::unexpected(var.error())

JobRecord ReadJob(const Rows& r, int i) {
  JobRecord j;
  j.seq = r.Int(i, 0);
  j.id = r.Text(i, 1);
  j.kind = r.Text(i, 2);
  j.state = ParseJobState(r.Text(i, 3)).value_or(JobState::kFailed);
  j.progress = r.Real(i, 4);
  j.eta_s = r.OptionalReal(i, 5);
  j.created_at = r.Text(i, 6);
  j.started_at = r.Text(i, 7);
  j.finished_at = r.Text(i, 8);
  j.config_json = r.Text(i, 9);
  j.config_hash = r.Text(i, 10);
  j.result_json = r.Text(i, 11);
  j.error_json = r.Text(i, 12);
  j.attempts = static_cast<int>(r.Int(i, 13));
  j.cancel_requested = r.Int(i, 14) != 0;
  j.crashes = static_cast<int>(r.Int(i, 15));
  j.lease_owner = r.Text(i, 16);
  return j;
}

RewardRecord ReadReward(const Rows& r, int i) {
  return RewardRecord{r.Int(i, 0), r.Text(i, 1), r.Text(i, 2), r.Text(i, 3), r.Text(i, 4), r.Text(i, 5), r.Text(i, 6)};
}

std::unexpected<Error> NotFound(std::string_view what, std::string_view id) {
  return MakeError(ErrorKind::kNotFound, "not_found", std::string(what) + " '" + std::string(id) + "' does not exist");
}

std::string CrashedError(int crashes, const std::string& cause) {
  return nlohmann::json{{"code", "worker_crashed"},
                        {"message", "crashed " + std::to_string(crashes) + (crashes == 1 ? " time: " : " times: ") + cause}}
      .dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

std::int64_t LeaseMs(double lease_s) { return static_cast<std::int64_t>(lease_s * 1000); }

Result<JobRecord> SelectJob(Connection& c, std::string_view id, bool for_update = false) {
  RA_PG_TRY(r, c.Exec(std::string("SELECT ") + kJobColumns + " FROM jobs WHERE id = $1" +
                          (for_update ? " FOR UPDATE" : ""),
                      {Text(id)}));
  if (r->Count() == 0) return NotFound("job", id);
  return ReadJob(*r, 0);
}

// Inside a transaction holding the job's row lock: its attempt ended without an outcome;
// crashes + 1, then queued again or failed for good at `max_attempts`.
Result<AbandonedJob> Abandon(Connection& c, const std::string& id, const std::string& cause, int max_attempts) {
  RA_PG_TRY(q, c.Exec("SELECT crashes, COALESCE(lease_owner, '') FROM jobs WHERE id = $1 AND state = 'running'",
                      {Text(id)}));
  if (q->Count() == 0) return NotFound("running job", id);
  AbandonedJob out{id, q->Text(0, 1), JobState::kQueued, static_cast<int>(q->Int(0, 0)) + 1};
  const bool fail = out.crashes >= max_attempts;
  out.state = fail ? JobState::kFailed : JobState::kQueued;
  const std::string now = NowRfc3339();
  RA_PG_TRY(u, c.Exec("UPDATE jobs SET state = $1, crashes = $2::INTEGER, last_error = $3, error = $4,"
                      " lease_owner = NULL, lease_expires_ms = NULL,"
                      " progress = CASE WHEN $5::BOOLEAN THEN progress ELSE 0 END, eta_s = NULL,"
                      " started_at = CASE WHEN $5::BOOLEAN THEN started_at ELSE NULL END, finished_at = $6,"
                      " updated_at = $7 WHERE id = $8 AND state = 'running'",
                      {Text(JobStateName(out.state)), Int(out.crashes), Text(cause),
                       TextOrNull(fail ? CrashedError(out.crashes, cause) : ""), Text(fail ? "true" : "false"),
                       TextOrNull(fail ? now : ""), Text(now), Text(id)}));
  // Failed for good: no coordinator will merge its tasks (a re-queued job keeps them).
  if (fail) RA_TRY(c.Exec("DELETE FROM tasks WHERE job_id = $1", {Text(id)}));
  return out;
}

class PostgresStore final : public Store {
 public:
  PostgresStore(std::unique_ptr<pg::Pool> pool, int version) : pool_(std::move(pool)), version_(version) {}

  std::string Backend() const override { return "postgresql"; }
  int SchemaVersion() const override { return version_; }

  Status Ping() override {
    return Run([](Connection& c) -> Status {
      RA_TRY(c.Exec("SELECT 1"));
      return {};
    });
  }

  Result<RewardInsert> InsertReward(const RewardRecord& reward) override {
    return Run([&](Connection& c) -> Result<RewardInsert> {
      RewardRecord rec = reward;
      if (rec.id.empty()) rec.id = NewId("rwd");
      rec.created_at = NowRfc3339();
      // ON CONFLICT: two submitters of the same name race safely; the loser reads the winner.
      RA_PG_TRY(ins, c.Exec("INSERT INTO rewards (id, name, source, params, spec, created_at)"
                            " VALUES ($1, $2, $3, $4, $5, $6) ON CONFLICT (name) DO NOTHING RETURNING seq",
                            {Text(rec.id), Text(rec.name), Text(rec.source), Text(rec.params_json),
                             Text(rec.spec_json), Text(rec.created_at)}));
      if (ins->Count() == 1) {
        rec.seq = ins->Int(0, 0);
        return RewardInsert{std::move(rec), true};
      }
      RA_PG_TRY(q, c.Exec(std::string("SELECT ") + kRewardColumns + " FROM rewards WHERE name = $1",
                          {Text(reward.name)}));
      if (q->Count() == 0) return MakeError(ErrorKind::kUnavailable, "db_unavailable", "reward vanished; retry");
      RewardRecord existing = ReadReward(*q, 0);
      if (existing.source == reward.source && existing.params_json == reward.params_json) {
        return RewardInsert{std::move(existing), false};
      }
      return MakeError(ErrorKind::kConflict, "name_taken",
                       "a reward named '" + reward.name + "' already exists with a different source or params (id " +
                           existing.id + ")");
    });
  }

  Result<RewardRecord> GetReward(std::string_view id) override {
    return Run([&](Connection& c) -> Result<RewardRecord> {
      RA_PG_TRY(q, c.Exec(std::string("SELECT ") + kRewardColumns + " FROM rewards WHERE id = $1", {Text(id)}));
      if (q->Count() == 0) return NotFound("reward", id);
      return ReadReward(*q, 0);
    });
  }

  Result<RewardPage> ListRewards(int limit, std::int64_t after_seq) override {
    return Run([&](Connection& c) -> Result<RewardPage> {
      RA_PG_TRY(q, c.Exec(std::string("SELECT ") + kRewardColumns +
                              " FROM rewards WHERE seq > $1::BIGINT ORDER BY seq ASC LIMIT $2::BIGINT",
                          {Int(after_seq), Int(std::int64_t{limit} + 1)}));
      RewardPage page;
      for (int i = 0; i < q->Count(); ++i) page.rewards.push_back(ReadReward(*q, i));
      page.next_after_seq = TrimPage(page.rewards, limit);
      return page;
    });
  }

  Status DeleteReward(std::string_view id) override {
    return Run([&](Connection& c) -> Status {
      Transaction tx(c);
      RA_TRY(tx.Begin());
      RA_PG_TRY(q, c.Exec("SELECT j.id FROM job_rewards jr JOIN jobs j ON j.id = jr.job_id"
                          " WHERE jr.reward_id = $1 AND j.state IN ('queued', 'running') LIMIT 1",
                          {Text(id)}));
      if (q->Count() > 0) {
        return MakeError(ErrorKind::kConflict, "reward_in_use",
                         "reward '" + std::string(id) + "' is used by active job " + q->Text(0, 0));
      }
      RA_PG_TRY(del, c.Exec("DELETE FROM rewards WHERE id = $1", {Text(id)}));
      if (del->Affected() == 0) return NotFound("reward", id);
      return tx.Commit();
    });
  }

  Result<JobRecord> InsertJob(const NewJob& job, int max_queued) override {
    return Run([&](Connection& c) -> Result<JobRecord> {
      Transaction tx(c);
      RA_TRY(tx.Begin());
      RA_TRY(c.Exec("SELECT pg_advisory_xact_lock($1::BIGINT)", {Int(kInsertJobLock)}));
      RA_PG_TRY(count, c.Exec("SELECT COUNT(*) FROM jobs WHERE state = 'queued'"));
      const std::int64_t queued = count->Int(0, 0);
      if (queued >= max_queued) {
        return MakeError(ErrorKind::kUnavailable, "queue_full",
                         "the job queue is full (" + std::to_string(queued) + " queued); retry later");
      }
      const std::string now = NowRfc3339();
      RA_TRY(c.Exec("INSERT INTO jobs (id, kind, state, config, config_hash, created_at, updated_at)"
                         " VALUES ($1, $2, 'queued', $3, $4, $5, $5)",
                         {Text(job.id), Text(job.kind), Text(job.config_json), Text(job.config_hash), Text(now)}));
      for (const std::string& rid : job.reward_ids) {
        RA_TRY(c.Exec("INSERT INTO job_rewards (job_id, reward_id) VALUES ($1, $2)"
                           " ON CONFLICT (job_id, reward_id) DO NOTHING",
                           {Text(job.id), Text(rid)}));
      }
      RA_PG_TRY(rec, SelectJob(c, job.id));
      RA_TRY(tx.Commit());
      return *rec;
    });
  }

  Result<std::optional<JobRecord>> FindSucceeded(std::string_view kind, std::string_view hash,
                                                 std::string_view config_json) override {
    return Run([&](Connection& c) -> Result<std::optional<JobRecord>> {
      RA_PG_TRY(q, c.Exec(std::string("SELECT ") + kJobColumns +
                              " FROM jobs WHERE config_hash = $1 AND kind = $2 AND state = 'succeeded'"
                              " AND config = $3 ORDER BY seq DESC LIMIT 1",
                          {Text(hash), Text(kind), Text(config_json)}));
      if (q->Count() == 0) return std::optional<JobRecord>();
      return std::optional<JobRecord>(ReadJob(*q, 0));
    });
  }

  Result<JobRecord> GetJob(std::string_view id) override {
    return Run([&](Connection& c) { return SelectJob(c, id); });
  }

  Result<JobPage> ListJobs(const JobFilter& f) override {
    return Run([&](Connection& c) -> Result<JobPage> {
      std::vector<pg::Param> params = {
          Int(f.before_seq > 0 ? f.before_seq : std::numeric_limits<std::int64_t>::max())};
      std::string sql = std::string("SELECT ") + kJobColumns + " FROM jobs WHERE seq < $1::BIGINT";
      if (f.state) {
        params.push_back(Text(JobStateName(*f.state)));
        sql += " AND state = $" + std::to_string(params.size());
      }
      if (!f.kind.empty()) {
        params.push_back(Text(f.kind));
        sql += " AND kind = $" + std::to_string(params.size());
      }
      params.push_back(Int(std::int64_t{f.limit} + 1));
      sql += " ORDER BY seq DESC LIMIT $" + std::to_string(params.size()) + "::BIGINT";
      RA_PG_TRY(q, c.Exec(sql, params));
      JobPage page;
      for (int i = 0; i < q->Count(); ++i) page.jobs.push_back(ReadJob(*q, i));
      page.next_before_seq = TrimPage(page.jobs, f.limit);
      return page;
    });
  }

  using Store::ClaimNextJob;
  using Store::RecoverAbandoned;

  Result<std::optional<JobRecord>> ClaimNextJob(const LeaseRequest& lease) override {
    return Run([&](Connection& c) -> Result<std::optional<JobRecord>> {
      // One statement, autocommitted: the sub-select locks the oldest queued row that no
      // other claimer has locked (SKIP LOCKED), the update takes it.
      RA_PG_TRY(q, c.Exec(std::string("UPDATE jobs SET state = 'running', started_at = $1, updated_at = $1,"
                                      " attempts = attempts + 1, progress = 0, eta_s = NULL, lease_owner = $2,"
                                      " lease_expires_ms = CASE WHEN $3::BIGINT > 0 THEN ") +
                              pg::kNowMs +
                              " + $3::BIGINT ELSE NULL END"
                              " WHERE seq = (SELECT seq FROM jobs WHERE state = 'queued' ORDER BY seq ASC"
                              " LIMIT 1 FOR UPDATE SKIP LOCKED) AND state = 'queued' RETURNING " +
                              kJobColumns,
                          {Text(NowRfc3339()), TextOrNull(lease.owner), Int(LeaseMs(lease.lease_s))}));
      if (q->Count() == 0) return std::optional<JobRecord>();
      return std::optional<JobRecord>(ReadJob(*q, 0));
    });
  }

  Result<LeaseStatus> RenewLease(std::string_view id, std::string_view owner, double lease_s) override {
    return Run([&](Connection& c) -> Result<LeaseStatus> {
      RA_PG_TRY(q, c.Exec(std::string("UPDATE jobs SET lease_expires_ms = ") + pg::kNowMs +
                              " + $1::BIGINT WHERE id = $2 AND state = 'running' AND lease_owner = $3"
                              " RETURNING cancel_requested",
                          {Int(LeaseMs(lease_s)), Text(id), Text(owner)}));
      LeaseStatus out;
      out.held = q->Count() == 1;
      out.cancel_requested = out.held && q->Int(0, 0) != 0;
      return out;
    });
  }

  Result<std::optional<AbandonedJob>> AbandonLease(std::string_view owner, const std::string& cause,
                                                   int max_attempts) override {
    return Run([&](Connection& c) -> Result<std::optional<AbandonedJob>> {
      Transaction tx(c);
      RA_TRY(tx.Begin());
      RA_PG_TRY(q, c.Exec("SELECT id FROM jobs WHERE state = 'running' AND lease_owner = $1 LIMIT 1 FOR UPDATE",
                          {Text(owner)}));
      if (q->Count() == 0) return std::optional<AbandonedJob>();
      RA_PG_TRY(out, Abandon(c, q->Text(0, 0), cause, max_attempts));
      RA_TRY(tx.Commit());
      return std::optional<AbandonedJob>(std::move(*out));
    });
  }

  Result<std::vector<AbandonedJob>> ExpireLeases(int max_attempts) override {
    return Run([&](Connection& c) -> Result<std::vector<AbandonedJob>> {
      Transaction tx(c);
      RA_TRY(tx.Begin());
      // SKIP LOCKED: several reapers (servers, workers) share the sweep without waiting.
      RA_PG_TRY(q, c.Exec(std::string("SELECT id FROM jobs WHERE state = 'running' AND lease_expires_ms IS NOT NULL"
                                      " AND lease_expires_ms < ") +
                          pg::kNowMs + " FOR UPDATE SKIP LOCKED"));
      std::vector<AbandonedJob> out;
      for (int i = 0; i < q->Count(); ++i) {
        RA_PG_TRY(a, Abandon(c, q->Text(i, 0), "its worker stopped renewing its lease (no heartbeat)", max_attempts));
        out.push_back(std::move(*a));
      }
      RA_TRY(tx.Commit());
      return out;
    });
  }

  Result<bool> UpdateProgress(std::string_view id, double progress, std::optional<double> eta_s) override {
    return Run([&](Connection& c) -> Result<bool> {
      RA_PG_TRY(q, c.Exec("UPDATE jobs SET progress = $1::DOUBLE PRECISION, eta_s = $2::DOUBLE PRECISION,"
                          " updated_at = $3 WHERE id = $4 AND state = 'running' RETURNING cancel_requested",
                          {pg::Real(std::clamp(progress, 0.0, 1.0)), pg::OptionalReal(eta_s), Text(NowRfc3339()),
                           Text(id)}));
      return q->Count() == 1 && q->Int(0, 0) != 0;
    });
  }

  Status FinishJob(std::string_view id, const JobOutcome& out) override {
    return Run([&](Connection& c) -> Status {
      Transaction tx(c);
      RA_TRY(tx.Begin());
      const std::string now = NowRfc3339();
      RA_PG_TRY(u, c.Exec("UPDATE jobs SET state = $1, result = $2, error = $3, eta_s = NULL,"
                          " progress = CASE WHEN $1 = 'succeeded' THEN 1 ELSE progress END,"
                          " finished_at = $4, updated_at = $4, lease_owner = NULL, lease_expires_ms = NULL"
                          " WHERE id = $5 AND state = 'running' AND ($6 = '' OR lease_owner = $6)",
                          {Text(JobStateName(out.state)), TextOrNull(out.result_json), TextOrNull(out.error_json),
                           Text(now), Text(id), Text(out.lease_owner)}));
      if (u->Affected() == 0) {
        return MakeError(ErrorKind::kConflict, "job_not_running", "job '" + std::string(id) + "' is not running");
      }
      for (const ArtifactRecord& a : out.artifacts) {
        RA_TRY(c.Exec("INSERT INTO artifacts (id, job_id, name, kind, content_type, size, data, created_at)"
                           " VALUES ($1, $2, $3, $4, $5, $6::BIGINT, $7::BYTEA, $8)",
                           {Text(a.id.empty() ? NewId("art") : a.id), Text(id), Text(a.name), Text(a.kind),
                            Text(a.content_type), Int(static_cast<std::int64_t>(a.data.size())), pg::Bytes(a.data),
                            Text(now)}));
      }
      RA_TRY(c.Exec("DELETE FROM tasks WHERE job_id = $1", {Text(id)}));  // merged into the result now
      return tx.Commit();
    });
  }

  Status RequeueJob(std::string_view id) override {
    return Run([&](Connection& c) -> Status {
      RA_TRY(c.Exec("UPDATE jobs SET state = 'queued', progress = 0, eta_s = NULL, started_at = NULL,"
                         " lease_owner = NULL, lease_expires_ms = NULL, updated_at = $1"
                         " WHERE id = $2 AND state = 'running'",
                         {Text(NowRfc3339()), Text(id)}));
      return {};
    });
  }

  Result<int> RecoverAbandoned(int max_attempts) override {
    return Run([&](Connection& c) -> Result<int> {
      Transaction tx(c);
      RA_TRY(tx.Begin());
      const std::string now = NowRfc3339();
      const std::string orphaned = std::string(" state = 'running' AND (lease_expires_ms IS NULL OR lease_expires_ms < ") +
                                   pg::kNowMs + ")";
      RA_TRY(c.Exec("UPDATE jobs SET state = 'cancelled', eta_s = NULL, finished_at = $1, updated_at = $1,"
                         " error = '{\"code\":\"cancelled\",\"message\":\"cancelled before a restart\"}'"
                         " WHERE cancel_requested = 1 AND" + orphaned,
                         {Text(now)}));
      RA_PG_TRY(q, c.Exec("SELECT id FROM jobs WHERE" + orphaned + " FOR UPDATE SKIP LOCKED"));
      int n = 0;
      for (int i = 0; i < q->Count(); ++i) {
        RA_PG_TRY(a, Abandon(c, q->Text(i, 0), "the server stopped while it ran", max_attempts));
        if (a->state == JobState::kQueued) ++n;
      }
      RA_TRY(tx.Commit());
      return n;
    });
  }

  Result<CancelOutcome> CancelJob(std::string_view id) override {
    return Run([&](Connection& c) -> Result<CancelOutcome> {
      Transaction tx(c);
      RA_TRY(tx.Begin());
      RA_PG_TRY(job, SelectJob(c, id, true));
      const std::string now = NowRfc3339();
      CancelOutcome outcome;
      if (IsFinal(job->state)) {
        return MakeError(ErrorKind::kConflict, "job_finished",
                         "job '" + std::string(id) + "' already " + std::string(JobStateName(job->state)));
      } else if (job->state == JobState::kQueued) {
        RA_TRY(c.Exec("UPDATE jobs SET state = 'cancelled', finished_at = $1, updated_at = $1,"
                           " error = '{\"code\":\"cancelled\",\"message\":\"cancelled while queued\"}'"
                           " WHERE id = $2 AND state = 'queued'",
                           {Text(now), Text(id)}));
        outcome = CancelOutcome::kCancelled;
      } else {
        RA_TRY(c.Exec("UPDATE jobs SET cancel_requested = 1, updated_at = $1 WHERE id = $2", {Text(now), Text(id)}));
        outcome = CancelOutcome::kRequested;
      }
      RA_TRY(tx.Commit());
      return outcome;
    });
  }

  Result<std::vector<JobCount>> CountJobs() override {
    return Run([&](Connection& c) -> Result<std::vector<JobCount>> {
      RA_PG_TRY(q, c.Exec("SELECT kind, state, COUNT(*) FROM jobs GROUP BY kind, state ORDER BY kind, state"));
      std::vector<JobCount> out;
      for (int i = 0; i < q->Count(); ++i) {
        if (auto state = ParseJobState(q->Text(i, 1))) out.push_back({q->Text(i, 0), *state, q->Int(i, 2)});
      }
      return out;
    });
  }

  Result<std::int64_t> CountQueued() override {
    return Run([&](Connection& c) -> Result<std::int64_t> {
      RA_PG_TRY(q, c.Exec("SELECT COUNT(*) FROM jobs WHERE state = 'queued'"));
      return q->Int(0, 0);
    });
  }

  Result<std::vector<ArtifactRecord>> ListArtifacts(std::string_view job_id) override {
    return Run([&](Connection& c) { return pg::ListArtifacts(c, job_id); });
  }
  Result<ArtifactRecord> GetArtifactInfo(std::string_view id) override {
    return Run([&](Connection& c) { return pg::GetArtifactInfo(c, id); });
  }
  Result<std::string> ReadArtifactRange(std::string_view id, std::int64_t offset, std::int64_t length) override {
    RA_CHECK(offset >= 0 && length >= 0);
    return Run([&](Connection& c) { return pg::ReadArtifactRange(c, id, offset, length); });
  }
  Result<ArtifactRecord> GetArtifact(std::string_view id) override {
    return Run([&](Connection& c) { return pg::GetArtifact(c, id); });
  }

  Result<WebhookRecord> InsertWebhook(std::string_view job_id, std::string_view url) override {
    return Run([&](Connection& c) { return pg::InsertWebhook(c, job_id, url); });
  }
  Result<std::vector<WebhookRecord>> DueWebhooks(std::int64_t now_ms, int limit) override {
    return Run([&](Connection& c) { return pg::DueWebhooks(c, now_ms, limit); });
  }
  Status RecordWebhookAttempt(const WebhookRecord& hook) override {
    return Run([&](Connection& c) { return pg::RecordWebhookAttempt(c, hook); });
  }
  Result<std::vector<WebhookRecord>> ListWebhooks(std::string_view job_id) override {
    return Run([&](Connection& c) { return pg::ListWebhooks(c, job_id); });
  }

  Status AddTasks(std::string_view job_id, const std::vector<NewTask>& tasks) override {
    return Run([&](Connection& c) { return pg::AddTasks(c, job_id, tasks); });
  }
  Result<std::optional<TaskRecord>> ClaimTask(const TaskClaim& claim) override {
    return Run([&](Connection& c) { return pg::ClaimTask(c, claim); });
  }
  Result<LeaseStatus> RenewTaskLease(std::string_view job_id, std::string_view key, std::string_view owner,
                                     double lease_s) override {
    return Run([&](Connection& c) { return pg::RenewTaskLease(c, job_id, key, owner, lease_s); });
  }
  Status FinishTask(std::string_view job_id, std::string_view key, bool ok, const std::string& text) override {
    return Run([&](Connection& c) { return pg::FinishTask(c, job_id, key, ok, text); });
  }
  Result<TaskCounts> CountTasks(std::string_view job_id) override {
    return Run([&](Connection& c) { return pg::CountTasks(c, job_id); });
  }
  Result<std::vector<TaskRecord>> ListTasks(std::string_view job_id) override {
    return Run([&](Connection& c) { return pg::ListTasks(c, job_id); });
  }

  Status PutWorker(const WorkerRecord& worker) override {
    return Run([&](Connection& c) { return pg::PutWorker(c, worker); });
  }
  Status RemoveWorker(std::string_view id) override {
    return Run([&](Connection& c) { return pg::RemoveWorker(c, id); });
  }
  Result<std::vector<WorkerRecord>> ListWorkers(double live_within_s) override {
    return Run([&](Connection& c) { return pg::ListWorkers(c, live_within_s); });
  }

  // PostgreSQL checks its own pages; what we can check is that the schema is ours.
  Result<std::string> IntegrityCheck() override {
    return Run([&](Connection& c) -> Result<std::string> {
      RA_PG_TRY(q, c.Exec("SELECT COALESCE(MAX(version), 0) FROM schema_migrations"));
      if (q->Int(0, 0) != version_) return std::string("schema version ") + q->Text(0, 0);
      return std::string("ok");
    });
  }

 private:
  // `op` on a pooled connection; once more on a fresh connection when the first try
  // failed because the database went away (restart, failover).
  template <typename Op>
  auto Run(Op&& op) -> decltype(op(std::declval<Connection&>())) {
    auto c = pool_->Acquire();
    auto result = op(*c);
    if (!result && result.error().kind == ErrorKind::kUnavailable && result.error().code == "db_unavailable") {
      if (c->Broken()) (void)c->Reset();
      result = op(*c);
    }
    return result;
  }

  std::unique_ptr<pg::Pool> pool_;
  int version_;
};

}  // namespace

Result<std::unique_ptr<Store>> OpenPostgresStore(const std::string& url, const PostgresOptions& options) {
  std::vector<std::unique_ptr<Connection>> conns;
  for (int i = 0; i < std::max(1, options.connections); ++i) {
    auto c = Connection::Open(url);
    if (!c) return std::unexpected(c.error());
    if (i == 0) {
      auto version = ApplyPostgresMigrations(**c);
      if (!version) return std::unexpected(version.error());
    }
    conns.push_back(std::move(*c));
  }
  return std::unique_ptr<Store>(
      new PostgresStore(std::make_unique<pg::Pool>(std::move(conns)), LatestSchemaVersion()));
}

}  // namespace ra::service
