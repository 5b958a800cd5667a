// TaskQueue on PostgreSQL. A claim's statement locks a claimable row with FOR UPDATE SKIP
// LOCKED, so claimers on many hosts pass each other instead of queueing on one row; what
// a lapsed lease does is LapsedTaskRule (job_rules.h). A claim, a renewal and a finish
// commit without waiting for the WAL flush (Durability::kRecomputable): one lost in a
// database crash only makes the task run again — its lease lapses, or it is queued — and
// the result is the same; the job's own outcome is written durably (docs/scale-out.md).
#include <nlohmann/json.hpp>

#include "service/store/job_rules.h"
#include "service/store/backend_roles.h"
#include "service/store/postgres/pool.h"
#include "service/store/rows.h"

namespace ra::service::pg {
namespace {

// Inside the claim's transaction: every running task whose lease lapsed goes back to the
// queue, or fails once claimed max_attempts times (only running rows are looked at,
// through the (state, lease_expires_ms) index; rows another claimer holds are its own).
Status ReleaseLapsed(Connection& c, int max_attempts) {
  RA_PG_TRY(q, c.Exec(std::string("SELECT job_id, key, attempts FROM tasks WHERE state = 'running'"
                                  " AND lease_expires_ms < ") +
                      kNowMs + " FOR UPDATE SKIP LOCKED"));
  for (int i = 0; i < q->Count(); ++i) {
    const TaskLapse rule = LapsedTaskRule(static_cast<int>(q->Int(i, 2)), max_attempts);
    RA_TRY(c.Exec("UPDATE tasks SET state = $1, error = COALESCE($2, error), owner = NULL, lease_expires_ms = NULL"
                  " WHERE job_id = $3 AND key = $4 AND state = 'running'",
                  {Text(rule.state), TextOrNull(rule.error_json), Text(q->Text(i, 0)), Text(q->Text(i, 1))}));
  }
  return {};
}

class Tasks final : public TaskQueue {
  Pool& pool_;

 public:
  explicit Tasks(Pool& pool) : pool_(pool) {}

  Status AddTasks(std::string_view job_id, const std::vector<NewTask>& tasks) override {
    return Run(pool_, [&](Connection& c) -> Status {
      // One statement for the batch: the key and spec arrays are unnested side by side.
      nlohmann::json keys = nlohmann::json::array(), specs = nlohmann::json::array();
      for (const NewTask& t : tasks) {
        keys.push_back(t.key);
        specs.push_back(t.spec_json);
      }
      RA_TRY(c.Exec("INSERT INTO tasks (job_id, key, spec, state)"
                    " SELECT $1, k, s, 'queued' FROM json_array_elements_text($2::JSON) WITH ORDINALITY AS a(k, n)"
                    " JOIN json_array_elements_text($3::JSON) WITH ORDINALITY AS b(s, m) ON n = m ORDER BY n"
                    " ON CONFLICT (job_id, key) DO NOTHING",
                    {Text(job_id), Text(keys.dump()), Text(specs.dump())}));
      return {};
    });
  }

  Result<std::optional<TaskRecord>> ClaimTask(const TaskClaim& claim) override {
    return Run(pool_, [&](Connection& c) -> Result<std::optional<TaskRecord>> {
      Transaction tx(c);
      RA_TRY(tx.Begin(Durability::kRecomputable));
      RA_TRY(ReleaseLapsed(c, claim.max_attempts));
      // The oldest running job with a queued task, and its first task no other claimer
      // has locked: running jobs in seq order, each one's queue through (job_id, state, seq).
      RA_PG_TRY(q, c.Exec(std::string("UPDATE tasks SET state = 'running', owner = $1, lease_expires_ms = ") +
                              kNowMs +
                              " + $2::BIGINT, attempts = attempts + 1 WHERE state = 'queued' AND seq = ("
                              "SELECT n.seq FROM jobs j CROSS JOIN LATERAL (SELECT t.seq FROM tasks t"
                              " WHERE t.job_id = j.id AND t.state = 'queued' ORDER BY t.seq LIMIT 1"
                              " FOR UPDATE SKIP LOCKED) n"
                              " WHERE j.state = 'running' AND j.cancel_requested = 0 AND ($3 = '' OR j.id = $3)"
                              " ORDER BY j.seq LIMIT 1) RETURNING " +
                              kTaskColumns,
                          {Text(claim.owner), Int(LeaseMs(claim.lease_s)), Text(claim.job_id)}));
      std::optional<TaskRecord> out;
      if (q->Count() == 1) out = DecodeTask(Row(*q, 0));
      RA_TRY(tx.Commit());
      return out;
    });
  }

  Result<LeaseStatus> RenewTaskLease(std::string_view job_id, std::string_view key, std::string_view owner,
                                     double lease_s) override {
    return Run(pool_, [&](Connection& c) -> Result<LeaseStatus> {
      Transaction tx(c);
      RA_TRY(tx.Begin(Durability::kRecomputable));
      RA_PG_TRY(q, c.Exec(std::string("UPDATE tasks t SET lease_expires_ms = ") + kNowMs +
                              " + $1::BIGINT FROM jobs j WHERE j.id = t.job_id AND t.job_id = $2 AND t.key = $3"
                              " AND t.state = 'running' AND t.owner = $4"
                              " RETURNING (j.state <> 'running' OR j.cancel_requested <> 0)::INTEGER",
                          {Int(LeaseMs(lease_s)), Text(job_id), Text(key), Text(owner)}));
      LeaseStatus out;
      out.held = q->Count() == 1;
      out.cancel_requested = out.held && q->Int(0, 0) != 0;
      RA_TRY(tx.Commit());
      return out;
    });
  }

  Status FinishTask(std::string_view job_id, std::string_view key, bool ok, const std::string& text) override {
    return Run(pool_, [&](Connection& c) -> Status {
      Transaction tx(c);
      RA_TRY(tx.Begin(Durability::kRecomputable));
      RA_TRY(c.Exec(std::string("UPDATE tasks SET state = $1, ") + (ok ? "result" : "error") +
                        " = $2, owner = NULL, lease_expires_ms = NULL"
                        " WHERE job_id = $3 AND key = $4 AND state IN ('queued', 'running')",
                    {Text(ok ? "done" : "failed"), Text(text), Text(job_id), Text(key)}));
      return tx.Commit();
    });
  }

  Result<TaskCounts> CountTasks(std::string_view job_id) override {
    return Run(pool_, [&](Connection& c) -> Result<TaskCounts> {
      RA_PG_TRY(r, c.Exec("SELECT state, COUNT(*) FROM tasks WHERE job_id = $1 GROUP BY state", {Text(job_id)}));
      TaskCounts out;
      for (int i = 0; i < r->Count(); ++i) out.Add(r->Text(i, 0), static_cast<int>(r->Int(i, 1)));
      return out;
    });
  }

  Result<std::vector<TaskRecord>> ListTasks(std::string_view job_id) override {
    return Run(pool_, [&](Connection& c) -> Result<std::vector<TaskRecord>> {
      RA_PG_TRY(r, c.Exec(std::string("SELECT ") + kTaskColumns + " FROM tasks WHERE job_id = $1 ORDER BY seq",
                          {Text(job_id)}));
      std::vector<TaskRecord> out;
      for (int i = 0; i < r->Count(); ++i) out.push_back(DecodeTask(Row(*r, i)));
      return out;
    });
  }
};

}  // namespace

}  // namespace ra::service::pg

namespace ra::service {

template <>
std::unique_ptr<TaskQueue> StoreRoles<pg::Pool>::Tasks(pg::Pool& pool) {
  return std::make_unique<pg::Tasks>(pool);
}

}  // namespace ra::service
