// JobLeases on a shared PostgreSQL database (docs/scale-out.md). Two differences from
// sqlite/leases.cc that a shared database needs:
//  * claims take the oldest queued job with `FOR UPDATE SKIP LOCKED`, so concurrent
//    claimers on any host skip each other's row instead of queueing behind its lock;
//  * leases are judged by the database's clock (kNowMs), and start-up recovery touches
//    only running jobs whose lease is absent or expired — other hosts' workers may be
//    running the rest right now.
// What happens to an abandoned attempt is AbandonRule (job_rules.h).
#include <algorithm>
#include <string>

#include "service/store/ids.h"
#include "service/store/job_rules.h"
#include "service/store/backend_roles.h"
#include "service/store/postgres/pool.h"
#include "service/store/rows.h"
#include "service/store/time_util.h"

namespace ra::service::pg {
namespace {

// Inside the caller's transaction: the tasks of a job that is final now go (merged into
// its result, or never to be merged).
Status DeleteTasks(Connection& c, std::string_view job_id) {
  RA_TRY(c.Exec("DELETE FROM tasks WHERE job_id = $1", {Text(job_id)}));
  return {};
}

// Inside a transaction holding the job's row lock: its attempt ended without an outcome.
Result<AbandonedJob> Abandon(Connection& c, const std::string& id, const std::string& cause, int max_attempts) {
  RA_PG_TRY(q, c.Exec("SELECT crashes, COALESCE(lease_owner, '') FROM jobs WHERE id = $1 AND state = 'running'",
                      {Text(id)}));
  if (q->Count() == 0) return NotFound("running job", id);
  const Abandonment rule = AbandonRule(static_cast<int>(q->Int(0, 0)), max_attempts, cause);
  AbandonedJob out{id, q->Text(0, 1), rule.state, rule.crashes};
  const std::string now = NowRfc3339();
  RA_PG_TRY(u, c.Exec("UPDATE jobs SET state = $1, crashes = $2::INTEGER, last_error = $3, error = $4,"
                      " lease_owner = NULL, lease_expires_ms = NULL,"
                      " progress = CASE WHEN $5::BOOLEAN THEN progress ELSE 0 END, eta_s = NULL,"
                      " started_at = CASE WHEN $5::BOOLEAN THEN started_at ELSE NULL END, finished_at = $6,"
                      " updated_at = $7 WHERE id = $8 AND state = 'running'",
                      {Text(JobStateName(rule.state)), Int(rule.crashes), Text(cause), TextOrNull(rule.error_json),
                       Text(rule.Failed() ? "true" : "false"), TextOrNull(rule.Failed() ? now : ""), Text(now),
                       Text(id)}));
  // Failed for good: no coordinator will merge its tasks (a re-queued job keeps them).
  if (rule.Failed()) RA_TRY(DeleteTasks(c, id));
  return out;
}

class Leases final : public JobLeases {
  Pool& pool_;

 public:
  explicit Leases(Pool& pool) : pool_(pool) {}

  using JobLeases::ClaimNextJob;
  using JobLeases::RecoverAbandoned;

  Result<std::optional<JobRecord>> ClaimNextJob(const LeaseRequest& lease) override {
    return Run(pool_, [&](Connection& c) -> Result<std::optional<JobRecord>> {
      // One statement, autocommitted: the sub-select locks the oldest queued row that no
      // other claimer has locked (SKIP LOCKED), the update takes it.
      RA_PG_TRY(q, c.Exec(std::string("UPDATE jobs SET state = 'running', started_at = $1, updated_at = $1,"
                                      " attempts = attempts + 1, progress = 0, eta_s = NULL, lease_owner = $2,"
                                      " lease_expires_ms = CASE WHEN $3::BIGINT > 0 THEN ") +
                              kNowMs +
                              " + $3::BIGINT ELSE NULL END"
                              " WHERE seq = (SELECT seq FROM jobs WHERE state = 'queued' ORDER BY seq ASC"
                              " LIMIT 1 FOR UPDATE SKIP LOCKED) AND state = 'queued' RETURNING " +
                              kJobColumns,
                          {Text(NowRfc3339()), TextOrNull(lease.owner), Int(LeaseMs(lease.lease_s))}));
      if (q->Count() == 0) return std::optional<JobRecord>();
      return std::optional<JobRecord>(DecodeJob(Row(*q, 0)));
    });
  }

  Result<LeaseStatus> RenewLease(std::string_view id, std::string_view owner, double lease_s) override {
    return Run(pool_, [&](Connection& c) -> Result<LeaseStatus> {
      RA_PG_TRY(q, c.Exec(std::string("UPDATE jobs SET lease_expires_ms = ") + kNowMs +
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
    return Run(pool_, [&](Connection& c) -> Result<std::optional<AbandonedJob>> {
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
    return Run(pool_, [&](Connection& c) -> Result<std::vector<AbandonedJob>> {
      Transaction tx(c);
      RA_TRY(tx.Begin());
      // SKIP LOCKED: several reapers (servers, workers) share the sweep without waiting.
      RA_PG_TRY(q, c.Exec(std::string("SELECT id FROM jobs WHERE state = 'running' AND lease_expires_ms IS NOT NULL"
                                      " AND lease_expires_ms < ") +
                          kNowMs + " FOR UPDATE SKIP LOCKED"));
      std::vector<AbandonedJob> out;
      for (int i = 0; i < q->Count(); ++i) {
        RA_PG_TRY(a, Abandon(c, q->Text(i, 0), kLeaseLapsedCause, max_attempts));
        out.push_back(std::move(*a));
      }
      RA_TRY(tx.Commit());
      return out;
    });
  }

  Result<bool> UpdateProgress(std::string_view id, double progress, std::optional<double> eta_s) override {
    return Run(pool_, [&](Connection& c) -> Result<bool> {
      // Advisory, and rewritten a moment later: no need to wait for the WAL flush (db.h).
      Transaction tx(c);
      RA_TRY(tx.Begin(Durability::kRecomputable));
      RA_PG_TRY(q, c.Exec("UPDATE jobs SET progress = $1::DOUBLE PRECISION, eta_s = $2::DOUBLE PRECISION,"
                          " updated_at = $3 WHERE id = $4 AND state = 'running' RETURNING cancel_requested",
                          {Real(std::clamp(progress, 0.0, 1.0)), OptionalReal(eta_s), Text(NowRfc3339()), Text(id)}));
      const bool cancel = q->Count() == 1 && q->Int(0, 0) != 0;
      RA_TRY(tx.Commit());
      return cancel;
    });
  }

  Status FinishJob(std::string_view id, const JobOutcome& out) override {
    return Run(pool_, [&](Connection& c) -> Status {
      Transaction tx(c);
      RA_TRY(tx.Begin());
      const std::string now = NowRfc3339();
      RA_PG_TRY(u, c.Exec("UPDATE jobs SET state = $1, result = $2, error = $3, eta_s = NULL,"
                          " progress = CASE WHEN $1 = 'succeeded' THEN 1 ELSE progress END,"
                          " finished_at = $4, updated_at = $4, lease_owner = NULL, lease_expires_ms = NULL"
                          " WHERE id = $5 AND state = 'running' AND ($6 = '' OR lease_owner = $6)",
                          {Text(JobStateName(out.state)), TextOrNull(out.result_json), TextOrNull(out.error_json),
                           Text(now), Text(id), Text(out.lease_owner)}));
      if (u->Affected() == 0) return JobNotRunning(id);
      for (const ArtifactRecord& a : out.artifacts) {
        RA_TRY(c.Exec("INSERT INTO artifacts (id, job_id, name, kind, content_type, size, data, created_at)"
                      " VALUES ($1, $2, $3, $4, $5, $6::BIGINT, $7::BYTEA, $8)",
                      {Text(a.id.empty() ? NewId("art") : a.id), Text(id), Text(a.name), Text(a.kind),
                       Text(a.content_type), Int(static_cast<std::int64_t>(a.data.size())), Bytes(a.data),
                       Text(now)}));
      }
      RA_TRY(DeleteTasks(c, id));  // merged into the result now
      return tx.Commit();
    });
  }

  Status RequeueJob(std::string_view id) override {
    return Run(pool_, [&](Connection& c) -> Status {
      RA_TRY(c.Exec("UPDATE jobs SET state = 'queued', progress = 0, eta_s = NULL, started_at = NULL,"
                    " lease_owner = NULL, lease_expires_ms = NULL, updated_at = $1"
                    " WHERE id = $2 AND state = 'running'",
                    {Text(NowRfc3339()), Text(id)}));
      return {};
    });
  }

  Result<int> RecoverAbandoned(int max_attempts) override {
    return Run(pool_, [&](Connection& c) -> Result<int> {
      Transaction tx(c);
      RA_TRY(tx.Begin());
      const std::string now = NowRfc3339();
      const std::string orphaned =
          std::string(" state = 'running' AND (lease_expires_ms IS NULL OR lease_expires_ms < ") + kNowMs + ")";
      RA_TRY(c.Exec("UPDATE jobs SET state = 'cancelled', eta_s = NULL, finished_at = $1, updated_at = $1,"
                    " error = $2 WHERE cancel_requested = 1 AND" + orphaned,
                    {Text(now), Text(kCancelledBeforeRestart)}));
      RA_PG_TRY(q, c.Exec("SELECT id FROM jobs WHERE" + orphaned + " FOR UPDATE SKIP LOCKED"));
      int n = 0;
      for (int i = 0; i < q->Count(); ++i) {
        RA_PG_TRY(a, Abandon(c, q->Text(i, 0), kServerStoppedCause, max_attempts));
        if (a->state == JobState::kQueued) ++n;
      }
      RA_TRY(tx.Commit());
      return n;
    });
  }
};

}  // namespace

}  // namespace ra::service::pg

namespace ra::service {

template <>
std::unique_ptr<JobLeases> StoreRoles<pg::Pool>::Leases(pg::Pool& pool) {
  return std::make_unique<pg::Leases>(pool);
}

}  // namespace ra::service
