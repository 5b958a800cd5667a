#include "service/store/sqlite_tasks.h"

#include <chrono>
#include <nlohmann/json.hpp>

namespace ra::service::sqlite {
namespace {

std::int64_t NowMs() {
  return std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::system_clock::now().time_since_epoch())
      .count();
}

constexpr const char* kTaskColumns = "job_id, key, spec, state, owner, attempts, result, error";

TaskRecord ReadTask(const Statement& s) {
  return {s.Text(0), s.Text(1), s.Text(2), s.Text(3), s.Text(4), static_cast<int>(s.Int(5)), s.Text(6), s.Text(7)};
}

std::string CrashedTaskError(int attempts) {
  return nlohmann::json{{"code", "task_crashed"},
                        {"message", "a task's worker was lost " + std::to_string(attempts) + " times (lease lapsed)"}}
      .dump();
}

}  // namespace

Status AddTasks(ConnectionPool& pool, std::string_view job_id, const std::vector<NewTask>& tasks) {
  auto c = pool.Writer();
  Transaction tx(*c);
  RA_TRY(tx.Begin());
  RA_ASSIGN_OR_RETURN(auto q, c->Prepare("INSERT INTO tasks (job_id, key, spec, state) VALUES (?, ?, ?, 'queued')"
                                         " ON CONFLICT (job_id, key) DO NOTHING"));
  for (const NewTask& t : tasks) {
    q->Reset();
    q->Bind(1, job_id).Bind(2, t.key).Bind(3, t.spec_json);
    RA_TRY(q->Run());
  }
  return tx.Commit();
}

Result<std::optional<TaskRecord>> ClaimTask(ConnectionPool& pool, const TaskClaim& claim) {
  auto c = pool.Writer();
  const std::int64_t now = NowMs();
  Transaction tx(*c);
  RA_TRY(tx.Begin());
  {
    // Lapsed leases first: back to the queue, or failed once lost max_attempts times.
    RA_ASSIGN_OR_RETURN(auto lapse,
                        c->Prepare("UPDATE tasks SET state = CASE WHEN attempts >= ? THEN 'failed' ELSE 'queued' END,"
                                   " error = CASE WHEN attempts >= ? THEN ? ELSE error END, owner = NULL,"
                                   " lease_expires_ms = NULL WHERE state = 'running' AND lease_expires_ms < ?"));
    lapse->Bind(1, std::int64_t{claim.max_attempts}).Bind(2, std::int64_t{claim.max_attempts});
    lapse->Bind(3, CrashedTaskError(claim.max_attempts)).Bind(4, now);
    RA_TRY(lapse->Run());
  }
  RA_ASSIGN_OR_RETURN(
      auto q, c->Prepare(std::string("UPDATE tasks SET state = 'running', owner = ?, lease_expires_ms = ?,"
                                     " attempts = attempts + 1 WHERE seq = (SELECT t.seq FROM jobs j JOIN tasks t"
                                     " ON t.job_id = j.id WHERE j.state = 'running' AND j.cancel_requested = 0"
                                     " AND (? = '' OR j.id = ?) AND t.state = 'queued'"
                                     " ORDER BY j.seq, t.seq LIMIT 1) RETURNING ") +
                         kTaskColumns));
  Statement& s = *q;
  s.Bind(1, claim.owner).Bind(2, now + static_cast<std::int64_t>(claim.lease_s * 1000));
  s.Bind(3, claim.job_id).Bind(4, claim.job_id);
  RA_ASSIGN_OR_RETURN(auto row, s.Step());
  std::optional<TaskRecord> out;
  if (row) {
    out = ReadTask(s);
    RA_TRY(s.Run());
  }
  RA_TRY(tx.Commit());
  return out;
}

Result<LeaseStatus> RenewTaskLease(ConnectionPool& pool, std::string_view job_id, std::string_view key,
                                   std::string_view owner, double lease_s) {
  auto c = pool.Writer();
  RA_ASSIGN_OR_RETURN(
      auto q,
      c->Prepare("UPDATE tasks SET lease_expires_ms = ? WHERE job_id = ? AND key = ? AND state = 'running'"
                 " AND owner = ? RETURNING (SELECT jobs.state <> 'running' OR jobs.cancel_requested <> 0 FROM jobs"
                 " WHERE id = tasks.job_id)"));
  Statement& s = *q;
  s.Bind(1, NowMs() + static_cast<std::int64_t>(lease_s * 1000)).Bind(2, job_id).Bind(3, key).Bind(4, owner);
  RA_ASSIGN_OR_RETURN(auto row, s.Step());
  LeaseStatus out;
  out.held = row;
  out.cancel_requested = row && s.Int(0) != 0;
  if (row) {
    RA_TRY(s.Run());
  }
  return out;
}

Status FinishTask(ConnectionPool& pool, std::string_view job_id, std::string_view key, bool ok,
                  const std::string& text) {
  auto c = pool.Writer();
  RA_ASSIGN_OR_RETURN(
      auto q, c->Prepare(ok ? "UPDATE tasks SET state = 'done', result = ?, owner = NULL, lease_expires_ms = NULL"
                              " WHERE job_id = ? AND key = ? AND state IN ('queued', 'running')"
                            : "UPDATE tasks SET state = 'failed', error = ?, owner = NULL, lease_expires_ms = NULL"
                              " WHERE job_id = ? AND key = ? AND state IN ('queued', 'running')"));
  q->Bind(1, text).Bind(2, job_id).Bind(3, key);
  return q->Run();
}

Result<TaskCounts> CountTasks(ConnectionPool& pool, std::string_view job_id) {
  auto c = pool.Reader();
  RA_ASSIGN_OR_RETURN(auto q, c->Prepare("SELECT state, COUNT(*) FROM tasks WHERE job_id = ? GROUP BY state"));
  q->Bind(1, job_id);
  TaskCounts out;
  for (;;) {
    RA_ASSIGN_OR_RETURN(auto row, q->Step());
    if (!row) break;
    out.Add(q->Text(0), static_cast<int>(q->Int(1)));
  }
  return out;
}

Result<std::vector<TaskRecord>> ListTasks(ConnectionPool& pool, std::string_view job_id) {
  auto c = pool.Reader();
  RA_ASSIGN_OR_RETURN(auto q,
                      c->Prepare(std::string("SELECT ") + kTaskColumns + " FROM tasks WHERE job_id = ? ORDER BY seq"));
  q->Bind(1, job_id);
  std::vector<TaskRecord> out;
  for (;;) {
    RA_ASSIGN_OR_RETURN(auto row, q->Step());
    if (!row) break;
    out.push_back(ReadTask(*q));
  }
  return out;
}

Status DeleteTasks(Connection& c, std::string_view job_id) {
  RA_ASSIGN_OR_RETURN(auto q, c.Prepare("DELETE FROM tasks WHERE job_id = ?"));
  q->Bind(1, job_id);
  return q->Run();
}

}  // namespace ra::service::sqlite
