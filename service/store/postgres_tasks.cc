#include "service/store/postgres_tasks.h"

#include <nlohmann/json.hpp>

#include "service/store/postgres_tables.h"

namespace ra::service::pg {
namespace {

constexpr const char* kTaskColumns = "job_id, key, spec, state, owner, attempts, result, error";

TaskRecord ReadTask(const Rows& r, int i) {
  return {r.Text(i, 0), r.Text(i, 1), r.Text(i, 2), r.Text(i, 3), r.Text(i, 4), static_cast<int>(r.Int(i, 5)),
          r.Text(i, 6), r.Text(i, 7)};
}

std::int64_t LeaseMs(double lease_s) { return static_cast<std::int64_t>(lease_s * 1000); }

}  // namespace

Status AddTasks(Connection& c, std::string_view job_id, const std::vector<NewTask>& tasks) {
  // One statement for the batch: the key and spec arrays are unnested side by side.
  nlohmann::json keys = nlohmann::json::array(), specs = nlohmann::json::array();
  for (const NewTask& t : tasks) {
    keys.push_back(t.key);
    specs.push_back(t.spec_json);
  }
  RA_TRY(
      c.Exec("INSERT INTO tasks (job_id, key, spec, state)"
             " SELECT $1, k, s, 'queued' FROM json_array_elements_text($2::JSON) WITH ORDINALITY AS a(k, n)"
             " JOIN json_array_elements_text($3::JSON) WITH ORDINALITY AS b(s, m) ON n = m ORDER BY n"
             " ON CONFLICT (job_id, key) DO NOTHING",
             {Text(job_id), Text(keys.dump()), Text(specs.dump())}));
  return {};
}

Result<std::optional<TaskRecord>> ClaimTask(Connection& c, const TaskClaim& claim) {
  // Lapsed leases first: back to the queue, or failed once lost max_attempts times (only
  // running rows are looked at, through the (state, lease_expires_ms) index).
  const std::string error =
      nlohmann::json{
          {"code", "task_crashed"},
          {"message", "a task's worker was lost " + std::to_string(claim.max_attempts) + " times (lease lapsed)"}}
          .dump();
  RA_TRY(c.Exec(std::string("UPDATE tasks SET state = CASE WHEN attempts >= $1::INTEGER THEN 'failed'"
                            " ELSE 'queued' END, error = CASE WHEN attempts >= $1::INTEGER THEN $2 ELSE"
                            " error END, owner = NULL, lease_expires_ms = NULL"
                            " WHERE state = 'running' AND lease_expires_ms < ") +
                    kNowMs,
                {Int(claim.max_attempts), Text(error)}));
  // The oldest running job with a queued task, and its first task no other claimer has
  // locked: running jobs in seq order, each one's queue through (job_id, state, seq).
  RA_ASSIGN_OR_RETURN(
      auto q,
      c.Exec(std::string("UPDATE tasks SET state = 'running', owner = $1, lease_expires_ms = ") + kNowMs +
                 " + $2::BIGINT, attempts = attempts + 1 WHERE state = 'queued' AND seq = ("
                 "SELECT n.seq FROM jobs j CROSS JOIN LATERAL (SELECT t.seq FROM tasks t"
                 " WHERE t.job_id = j.id AND t.state = 'queued' ORDER BY t.seq LIMIT 1 FOR UPDATE SKIP LOCKED) n"
                 " WHERE j.state = 'running' AND j.cancel_requested = 0 AND ($3 = '' OR j.id = $3)"
                 " ORDER BY j.seq LIMIT 1) RETURNING " +
                 kTaskColumns,
             {Text(claim.owner), Int(LeaseMs(claim.lease_s)), Text(claim.job_id)}));
  if (q.Count() == 0) return std::optional<TaskRecord>();
  return std::optional<TaskRecord>(ReadTask(q, 0));
}

Result<LeaseStatus> RenewTaskLease(Connection& c, std::string_view job_id, std::string_view key, std::string_view owner,
                                   double lease_s) {
  RA_ASSIGN_OR_RETURN(auto q,
                      c.Exec(std::string("UPDATE tasks t SET lease_expires_ms = ") + kNowMs +
                                 " + $1::BIGINT FROM jobs j WHERE j.id = t.job_id AND t.job_id = $2 AND t.key = $3"
                                 " AND t.state = 'running' AND t.owner = $4"
                                 " RETURNING (j.state <> 'running' OR j.cancel_requested <> 0)::INTEGER",
                             {Int(LeaseMs(lease_s)), Text(job_id), Text(key), Text(owner)}));
  LeaseStatus out;
  out.held = q.Count() == 1;
  out.cancel_requested = out.held && q.Int(0, 0) != 0;
  return out;
}

Status FinishTask(Connection& c, std::string_view job_id, std::string_view key, bool ok, const std::string& text) {
  RA_TRY(c.Exec(std::string("UPDATE tasks SET state = $1, ") + (ok ? "result" : "error") +
                    " = $2, owner = NULL, lease_expires_ms = NULL"
                    " WHERE job_id = $3 AND key = $4 AND state IN ('queued', 'running')",
                {Text(ok ? "done" : "failed"), Text(text), Text(job_id), Text(key)}));
  return {};
}

Result<TaskCounts> CountTasks(Connection& c, std::string_view job_id) {
  RA_ASSIGN_OR_RETURN(auto r,
                      c.Exec("SELECT state, COUNT(*) FROM tasks WHERE job_id = $1 GROUP BY state", {Text(job_id)}));
  TaskCounts out;
  for (int i = 0; i < r.Count(); ++i) out.Add(r.Text(i, 0), static_cast<int>(r.Int(i, 1)));
  return out;
}

Result<std::vector<TaskRecord>> ListTasks(Connection& c, std::string_view job_id) {
  RA_ASSIGN_OR_RETURN(
      auto r,
      c.Exec(std::string("SELECT ") + kTaskColumns + " FROM tasks WHERE job_id = $1 ORDER BY seq", {Text(job_id)}));
  std::vector<TaskRecord> out;
  for (int i = 0; i < r.Count(); ++i) out.push_back(ReadTask(r, i));
  return out;
}

}  // namespace ra::service::pg
