// JobQueue on a shared PostgreSQL database (docs/scale-out.md): the same semantics as
// sqlite/jobs.cc, with row locks where other hosts may write the same rows.
#include <limits>
#include <string>

#include "service/store/job_rules.h"
#include "service/store/backend_roles.h"
#include "service/store/postgres/pool.h"
#include "service/store/rows.h"
#include "service/store/time_util.h"

namespace ra::service::pg {
namespace {

// Serialises InsertJob's "is the queue full?" check with its insert across processes.
constexpr std::int64_t kInsertJobLock = 0x7261'6a6f'6273;

Result<JobRecord> SelectJob(Connection& c, std::string_view id, bool for_update = false) {
  RA_PG_TRY(r, c.Exec(std::string("SELECT ") + kJobColumns + " FROM jobs WHERE id = $1" +
                          (for_update ? " FOR UPDATE" : ""),
                      {Text(id)}));
  if (r->Count() == 0) return NotFound("job", id);
  return DecodeJob(Row(*r, 0));
}

Result<std::int64_t> Queued(Connection& c) {
  RA_PG_TRY(count, c.Exec("SELECT COUNT(*) FROM jobs WHERE state = 'queued'"));
  return count->Int(0, 0);
}

class Jobs final : public JobQueue {
  Pool& pool_;

 public:
  explicit Jobs(Pool& pool) : pool_(pool) {}

  Result<JobRecord> InsertJob(const NewJob& job, int max_queued) override {
    return Run(pool_, [&](Connection& c) -> Result<JobRecord> {
      Transaction tx(c);
      RA_TRY(tx.Begin());
      RA_TRY(c.Exec("SELECT pg_advisory_xact_lock($1::BIGINT)", {Int(kInsertJobLock)}));
      RA_ASSIGN_OR_RETURN(const std::int64_t queued, Queued(c));
      if (queued >= max_queued) return QueueFull(queued);
      const std::string now = NowRfc3339();
      RA_TRY(c.Exec("INSERT INTO jobs (id, kind, state, config, config_hash, created_at, updated_at, from_job)"
                    " VALUES ($1, $2, 'queued', $3, $4, $5, $5, $6)",
                    {Text(job.id), Text(job.kind), Text(job.config_json), Text(job.config_hash), Text(now),
                     TextOrNull(job.from_job)}));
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
    return Run(pool_, [&](Connection& c) -> Result<std::optional<JobRecord>> {
      RA_PG_TRY(q, c.Exec(std::string("SELECT ") + kJobColumns +
                              " FROM jobs WHERE config_hash = $1 AND kind = $2 AND state = 'succeeded'"
                              " AND config = $3 ORDER BY seq DESC LIMIT 1",
                          {Text(hash), Text(kind), Text(config_json)}));
      if (q->Count() == 0) return std::optional<JobRecord>();
      return std::optional<JobRecord>(DecodeJob(Row(*q, 0)));
    });
  }

  Result<JobRecord> GetJob(std::string_view id) override {
    return Run(pool_, [&](Connection& c) { return SelectJob(c, id); });
  }

  Result<JobPage> ListJobs(const JobFilter& f) override {
    return Run(pool_, [&](Connection& c) -> Result<JobPage> {
      std::vector<Param> params = {Int(f.before_seq > 0 ? f.before_seq : std::numeric_limits<std::int64_t>::max())};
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
      for (int i = 0; i < q->Count(); ++i) page.jobs.push_back(DecodeJob(Row(*q, i)));
      page.next_before_seq = TrimPage(page.jobs, f.limit);
      return page;
    });
  }

  Result<CancelOutcome> CancelJob(std::string_view id) override {
    return Run(pool_, [&](Connection& c) -> Result<CancelOutcome> {
      Transaction tx(c);
      RA_TRY(tx.Begin());
      RA_PG_TRY(job, SelectJob(c, id, true));
      const std::string now = NowRfc3339();
      CancelOutcome outcome = CancelOutcome::kRequested;
      switch (CancelRule(job->state)) {
        case CancelStep::kRefuse: return JobFinished(id, job->state);
        case CancelStep::kCancelNow:
          RA_TRY(c.Exec("UPDATE jobs SET state = 'cancelled', finished_at = $1, updated_at = $1, error = $2"
                        " WHERE id = $3 AND state = 'queued'",
                        {Text(now), Text(kCancelledWhileQueued), Text(id)}));
          outcome = CancelOutcome::kCancelled;
          break;
        case CancelStep::kRequest:
          RA_TRY(c.Exec("UPDATE jobs SET cancel_requested = 1, updated_at = $1 WHERE id = $2", {Text(now), Text(id)}));
          break;
      }
      RA_TRY(tx.Commit());
      return outcome;
    });
  }

  Result<std::vector<JobCount>> CountJobs() override {
    return Run(pool_, [&](Connection& c) -> Result<std::vector<JobCount>> {
      RA_PG_TRY(q, c.Exec("SELECT kind, state, COUNT(*) FROM jobs GROUP BY kind, state ORDER BY kind, state"));
      std::vector<JobCount> out;
      for (int i = 0; i < q->Count(); ++i) {
        if (auto state = ParseJobState(q->Text(i, 1))) out.push_back({q->Text(i, 0), *state, q->Int(i, 2)});
      }
      return out;
    });
  }

  Result<std::int64_t> CountQueued() override {
    return Run(pool_, [&](Connection& c) { return Queued(c); });
  }
};

}  // namespace

}  // namespace ra::service::pg

namespace ra::service {

template <>
std::unique_ptr<JobQueue> StoreRoles<pg::Pool>::Jobs(pg::Pool& pool) {
  return std::make_unique<pg::Jobs>(pool);
}

}  // namespace ra::service
