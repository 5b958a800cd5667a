#include "service/store/sqlite_webhooks.h"

#include "service/store/ids.h"
#include "service/store/time_util.h"

namespace ra::service::sqlite {
namespace {

constexpr const char* kColumns =
    "w.id, w.job_id, w.url, w.state, w.attempts, w.last_status, w.last_error, w.next_attempt_ms, "
    "w.created_at, w.updated_at, w.delivered_at";

WebhookRecord Read(const Statement& s) {
  WebhookRecord w;
  w.id = s.Text(0);
  w.job_id = s.Text(1);
  w.url = s.Text(2);
  w.state = s.Text(3);
  w.attempts = static_cast<int>(s.Int(4));
  w.last_status = static_cast<int>(s.Int(5));
  w.last_error = s.Text(6);
  w.next_attempt_ms = s.Int(7);
  w.created_at = s.Text(8);
  w.updated_at = s.Text(9);
  w.delivered_at = s.Text(10);
  return w;
}

Result<std::vector<WebhookRecord>> Collect(Statement& q) {
  std::vector<WebhookRecord> out;
  for (;;) {
    RA_ASSIGN_OR_RETURN(auto row, q.Step());
    if (!row) break;
    out.push_back(Read(q));
  }
  return out;
}

}  // namespace

Result<WebhookRecord> InsertWebhook(ConnectionPool& pool, std::string_view job_id, std::string_view url) {
  auto c = pool.Writer();
  WebhookRecord w;
  w.id = NewId("whk");
  w.job_id = std::string(job_id);
  w.url = std::string(url);
  w.created_at = w.updated_at = NowRfc3339();
  RA_ASSIGN_OR_RETURN(auto q, c->Prepare(
      "INSERT INTO webhooks (id, job_id, url, state, created_at, updated_at) VALUES (?, ?, ?, 'pending', ?, ?)"));
  q->Bind(1, w.id).Bind(2, w.job_id).Bind(3, w.url).Bind(4, w.created_at).Bind(5, w.updated_at);
  RA_TRY(q->Run());
  return w;
}

Result<std::vector<WebhookRecord>> DueWebhooks(ConnectionPool& pool, std::int64_t now_ms, int limit) {
  auto c = pool.Reader();
  RA_ASSIGN_OR_RETURN(auto q, c->Prepare(std::string("SELECT ") + kColumns +
                      " FROM webhooks w JOIN jobs j ON j.id = w.job_id"
                      " WHERE w.state = 'pending' AND w.next_attempt_ms <= ?"
                      " AND j.state IN ('succeeded', 'failed', 'cancelled')"
                      " ORDER BY w.next_attempt_ms, w.seq LIMIT ?"));
  q->Bind(1, now_ms).Bind(2, std::int64_t{limit});
  return Collect(*q);
}

Status RecordWebhookAttempt(ConnectionPool& pool, const WebhookRecord& hook) {
  auto c = pool.Writer();
  const std::string now = NowRfc3339();
  RA_ASSIGN_OR_RETURN(auto q, c->Prepare(
      "UPDATE webhooks SET attempts = ?, last_status = ?, last_error = ?, state = ?, next_attempt_ms = ?,"
      " updated_at = ?, delivered_at = ? WHERE id = ?"));
  q->Bind(1, std::int64_t{hook.attempts}).Bind(2, std::int64_t{hook.last_status}).Bind(3, hook.last_error);
  q->Bind(4, hook.state).Bind(5, hook.next_attempt_ms).Bind(6, now);
  q->BindTextOrNull(7, hook.state == "delivered" ? now : std::string()).Bind(8, hook.id);
  return q->Run();
}

Result<std::vector<WebhookRecord>> ListWebhooks(ConnectionPool& pool, std::string_view job_id) {
  auto c = pool.Reader();
  RA_ASSIGN_OR_RETURN(auto q, c->Prepare(std::string("SELECT ") + kColumns + " FROM webhooks w WHERE w.job_id = ? ORDER BY w.seq"));
  q->Bind(1, job_id);
  return Collect(*q);
}

}  // namespace ra::service::sqlite
