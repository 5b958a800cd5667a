// JobQueue on SQLite. Writes go through the one writer connection, each in a BEGIN
// IMMEDIATE transaction; reads use pooled connections that WAL lets run alongside.
#include <limits>
#include <string>

#include "service/store/job_rules.h"
#include "service/store/rows.h"
#include "service/store/backend_roles.h"
#include "service/store/sqlite/pool.h"
#include "service/store/time_util.h"

namespace ra::service::sqlite {
namespace {

Result<JobRecord> SelectJob(Connection& c, std::string_view id) {
  RA_TRY_STMT(q, c, std::string("SELECT ") + kJobColumns + " FROM jobs WHERE id = ?");
  q.Bind(1, id);
  RA_ASSIGN_OR_RETURN(const bool row, q.Step());
  if (!row) return NotFound("job", id);
  JobRecord j = DecodeJob(q);
  q.Reset();
  return j;
}

Result<std::int64_t> Queued(Connection& c) {
  RA_TRY_STMT(q, c, "SELECT COUNT(*) FROM jobs WHERE state = 'queued'");
  RA_TRY(q.Step());  // COUNT(*) always has its one row
  const std::int64_t n = q.Int(0);
  q.Reset();
  return n;
}

class Jobs final : public JobQueue {
  ConnectionPool& pool_;

 public:
  explicit Jobs(ConnectionPool& pool) : pool_(pool) {}

  Result<JobRecord> InsertJob(const NewJob& job, int max_queued) override {
    auto c = pool_.Writer();
    Transaction tx(*c);
    RA_TRY(tx.Begin());
    RA_ASSIGN_OR_RETURN(const std::int64_t queued, Queued(*c));
    if (queued >= max_queued) return QueueFull(queued);
    const std::string now = NowRfc3339();
    {
      RA_TRY_STMT(ins, *c,
                  "INSERT INTO jobs (id, kind, state, config, config_hash, created_at, updated_at, from_job) "
                  "VALUES (?, ?, 'queued', ?, ?, ?, ?, ?)");
      ins.Bind(1, job.id).Bind(2, job.kind).Bind(3, job.config_json).Bind(4, job.config_hash);
      ins.Bind(5, now).Bind(6, now).BindTextOrNull(7, job.from_job);
      RA_TRY(ins.Run());
    }
    for (const std::string& rid : job.reward_ids) {
      RA_TRY_STMT(link, *c,
                  "INSERT INTO job_rewards (job_id, reward_id) VALUES (?, ?) "
                  "ON CONFLICT (job_id, reward_id) DO NOTHING");
      link.Bind(1, job.id).Bind(2, rid);
      RA_TRY(link.Run());
    }
    auto rec = SelectJob(*c, job.id);
    if (!rec) return rec;
    RA_TRY(tx.Commit());
    return rec;
  }

  Result<std::optional<JobRecord>> FindSucceeded(std::string_view kind, std::string_view hash,
                                                 std::string_view config_json) override {
    auto c = pool_.Reader();
    RA_TRY_STMT(q, *c,
                std::string("SELECT ") + kJobColumns +
                    " FROM jobs WHERE config_hash = ? AND kind = ? AND state = 'succeeded' ORDER BY seq DESC");
    q.Bind(1, hash).Bind(2, kind);
    for (;;) {
      RA_ASSIGN_OR_RETURN(const bool row, q.Step());
      if (!row) return std::optional<JobRecord>();
      JobRecord j = DecodeJob(q);
      if (j.config_json == config_json) {
        q.Reset();
        return std::optional<JobRecord>(std::move(j));
      }
    }
  }

  Result<JobRecord> GetJob(std::string_view id) override {
    auto c = pool_.Reader();
    return SelectJob(*c, id);
  }

  Result<JobPage> ListJobs(const JobFilter& f) override {
    std::string sql = std::string("SELECT ") + kJobColumns + " FROM jobs WHERE seq < ?";
    if (f.state) sql += " AND state = ?";
    if (!f.kind.empty()) sql += " AND kind = ?";
    sql += " ORDER BY seq DESC LIMIT ?";
    auto c = pool_.Reader();
    RA_TRY_STMT(q, *c, sql);
    int i = 1;
    q.Bind(i++, f.before_seq > 0 ? f.before_seq : std::numeric_limits<std::int64_t>::max());
    if (f.state) q.Bind(i++, JobStateName(*f.state));
    if (!f.kind.empty()) q.Bind(i++, f.kind);
    q.Bind(i++, std::int64_t{f.limit} + 1);
    JobPage page;
    for (;;) {
      RA_ASSIGN_OR_RETURN(const bool row, q.Step());
      if (!row) break;
      page.jobs.push_back(DecodeJob(q));
    }
    page.next_before_seq = TrimPage(page.jobs, f.limit);
    return page;
  }

  Result<CancelOutcome> CancelJob(std::string_view id) override {
    auto c = pool_.Writer();
    Transaction tx(*c);
    RA_TRY(tx.Begin());
    auto job = SelectJob(*c, id);
    if (!job) return std::unexpected(job.error());
    const std::string now = NowRfc3339();
    CancelOutcome outcome = CancelOutcome::kRequested;
    switch (CancelRule(job->state)) {
      case CancelStep::kRefuse: return JobFinished(id, job->state);
      case CancelStep::kCancelNow: {
        RA_TRY_STMT(u, *c,
                    "UPDATE jobs SET state = 'cancelled', finished_at = ?, updated_at = ?, error = ? "
                    "WHERE id = ? AND state = 'queued'");
        u.Bind(1, now).Bind(2, now).Bind(3, kCancelledWhileQueued).Bind(4, id);
        RA_TRY(u.Run());
        outcome = CancelOutcome::kCancelled;
        break;
      }
      case CancelStep::kRequest: {
        RA_TRY_STMT(u, *c, "UPDATE jobs SET cancel_requested = 1, updated_at = ? WHERE id = ?");
        u.Bind(1, now).Bind(2, id);
        RA_TRY(u.Run());
        break;
      }
    }
    RA_TRY(tx.Commit());
    return outcome;
  }

  Result<std::vector<JobCount>> CountJobs() override {
    auto c = pool_.Reader();
    RA_TRY_STMT(q, *c, "SELECT kind, state, COUNT(*) FROM jobs GROUP BY kind, state");
    std::vector<JobCount> out;
    for (;;) {
      RA_ASSIGN_OR_RETURN(const bool row, q.Step());
      if (!row) break;
      if (auto state = ParseJobState(q.Text(1))) out.push_back({q.Text(0), *state, q.Int(2)});
    }
    return out;
  }

  Result<std::int64_t> CountQueued() override {
    auto c = pool_.Reader();
    return Queued(*c);
  }
};

}  // namespace

}  // namespace ra::service::sqlite

namespace ra::service {

template <>
std::unique_ptr<JobQueue> StoreRoles<sqlite::ConnectionPool>::Jobs(sqlite::ConnectionPool& pool) {
  return std::make_unique<sqlite::Jobs>(pool);
}

}  // namespace ra::service
