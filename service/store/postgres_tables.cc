#include "service/store/postgres_tables.h"

#include <algorithm>
#include <cstdint>
#include <limits>
#include <string>

#include "service/store/ids.h"
#include "service/store/time_util.h"

namespace ra::service::pg {
namespace {

constexpr const char* kHookColumns =
    "w.id, w.job_id, w.url, w.state, w.attempts, w.last_status, w.last_error, w.next_attempt_ms, "
    "w.created_at, w.updated_at, w.delivered_at";

std::vector<WebhookRecord> ReadHooks(const Rows& r) {
  std::vector<WebhookRecord> out;
  for (int i = 0; i < r.Count(); ++i) {
    WebhookRecord w;
    w.id = r.Text(i, 0);
    w.job_id = r.Text(i, 1);
    w.url = r.Text(i, 2);
    w.state = r.Text(i, 3);
    w.attempts = static_cast<int>(r.Int(i, 4));
    w.last_status = static_cast<int>(r.Int(i, 5));
    w.last_error = r.Text(i, 6);
    w.next_attempt_ms = r.Int(i, 7);
    w.created_at = r.Text(i, 8);
    w.updated_at = r.Text(i, 9);
    w.delivered_at = r.Text(i, 10);
    out.push_back(std::move(w));
  }
  return out;
}

constexpr const char* kArtifactColumns = "id, job_id, name, kind, content_type, size, created_at";

ArtifactRecord ReadArtifact(const Rows& r, int i) {
  ArtifactRecord a;
  a.id = r.Text(i, 0);
  a.job_id = r.Text(i, 1);
  a.name = r.Text(i, 2);
  a.kind = r.Text(i, 3);
  a.content_type = r.Text(i, 4);
  a.size = r.Int(i, 5);
  a.created_at = r.Text(i, 6);
  return a;
}

}  // namespace

Result<std::vector<ArtifactRecord>> ListArtifacts(Connection& c, std::string_view job_id) {
  RA_ASSIGN_OR_RETURN(
      auto r, c.Exec(std::string("SELECT ") + kArtifactColumns + " FROM artifacts WHERE job_id = $1 ORDER BY seq",
                     {Text(job_id)}));
  std::vector<ArtifactRecord> out;
  for (int i = 0; i < r.Count(); ++i) out.push_back(ReadArtifact(r, i));
  return out;
}

Result<ArtifactRecord> GetArtifactInfo(Connection& c, std::string_view id) {
  RA_ASSIGN_OR_RETURN(auto r,
                      c.Exec(std::string("SELECT ") + kArtifactColumns + " FROM artifacts WHERE id = $1", {Text(id)}));
  if (r.Count() == 0) {
    return MakeError(ErrorKind::kNotFound, "not_found", "artifact '" + std::string(id) + "' does not exist");
  }
  return ReadArtifact(r, 0);
}

// substring() on bytea detoasts only the slice it needs (all of it up to the slice's end
// for a compressed value), so a streamed download does not ship the whole blob per chunk.
Result<std::string> ReadArtifactRange(Connection& c, std::string_view id, std::int64_t offset, std::int64_t length) {
  // substring(bytea) takes int4 positions; a bytea holds at most 1 GB, so clamping loses nothing.
  constexpr std::int64_t kMaxInt = std::numeric_limits<std::int32_t>::max() - 1;
  RA_ASSIGN_OR_RETURN(auto r,
                      c.Exec("SELECT substring(data FROM $2::INTEGER + 1 FOR $3::INTEGER) FROM artifacts WHERE id = $1",
                             {Text(id), Int(std::min(offset, kMaxInt)), Int(std::min(length, kMaxInt))}, true));
  if (r.Count() == 0) {
    return MakeError(ErrorKind::kNotFound, "not_found", "artifact '" + std::string(id) + "' does not exist");
  }
  return r.Text(0, 0);
}

Result<ArtifactRecord> GetArtifact(Connection& c, std::string_view id) {
  auto info = GetArtifactInfo(c, id);
  if (!info) return info;
  ArtifactRecord a = std::move(*info);
  // The bytes in binary result format: exactly what was stored, no hex decoding.
  RA_ASSIGN_OR_RETURN(auto d, c.Exec("SELECT data FROM artifacts WHERE id = $1", {Text(id)}, true));
  if (d.Count() == 1) a.data = d.Text(0, 0);
  return a;
}

Result<WebhookRecord> InsertWebhook(Connection& c, std::string_view job_id, std::string_view url) {
  WebhookRecord w;
  w.id = NewId("whk");
  w.job_id = std::string(job_id);
  w.url = std::string(url);
  w.created_at = w.updated_at = NowRfc3339();
  RA_ASSIGN_OR_RETURN(auto r,
                      c.Exec("INSERT INTO webhooks (id, job_id, url, state, created_at, updated_at) "
                             "VALUES ($1, $2, $3, 'pending', $4, $5)",
                             {Text(w.id), Text(w.job_id), Text(w.url), Text(w.created_at), Text(w.updated_at)}));
  return w;
}

Result<std::vector<WebhookRecord>> DueWebhooks(Connection& c, std::int64_t now_ms, int limit) {
  RA_ASSIGN_OR_RETURN(auto r, c.Exec(std::string("SELECT ") + kHookColumns +
                                         " FROM webhooks w JOIN jobs j ON j.id = w.job_id"
                                         " WHERE w.state = 'pending' AND w.next_attempt_ms <= $1::BIGINT"
                                         " AND j.state IN ('succeeded', 'failed', 'cancelled')"
                                         " ORDER BY w.next_attempt_ms, w.seq LIMIT $2::BIGINT",
                                     {Int(now_ms), Int(limit)}));
  return ReadHooks(r);
}

Status RecordWebhookAttempt(Connection& c, const WebhookRecord& hook) {
  const std::string now = NowRfc3339();
  RA_ASSIGN_OR_RETURN(
      auto r,
      c.Exec("UPDATE webhooks SET attempts = $1::INTEGER, last_status = $2::INTEGER, last_error = $3, state = $4,"
             " next_attempt_ms = $5::BIGINT, updated_at = $6, delivered_at = $7 WHERE id = $8",
             {Int(hook.attempts), Int(hook.last_status), Text(hook.last_error), Text(hook.state),
              Int(hook.next_attempt_ms), Text(now), TextOrNull(hook.state == "delivered" ? now : ""), Text(hook.id)}));
  return {};
}

Result<std::vector<WebhookRecord>> ListWebhooks(Connection& c, std::string_view job_id) {
  RA_ASSIGN_OR_RETURN(
      auto r, c.Exec(std::string("SELECT ") + kHookColumns + " FROM webhooks w WHERE w.job_id = $1 ORDER BY w.seq",
                     {Text(job_id)}));
  return ReadHooks(r);
}

Status PutWorker(Connection& c, const WorkerRecord& w) {
  RA_ASSIGN_OR_RETURN(
      auto r,
      c.Exec(std::string("INSERT INTO workers (id, host, pid, concurrency, running, load_avg, state, started_at,"
                         " heartbeat_at, heartbeat_ms) VALUES ($1, $2, $3::INTEGER, $4::INTEGER, $5::INTEGER,"
                         " $6::DOUBLE PRECISION, $7, $8, $9, ") +
                 kNowMs +
                 ") ON CONFLICT (id) DO UPDATE SET host = excluded.host, pid = excluded.pid,"
                 " concurrency = excluded.concurrency, running = excluded.running, load_avg = excluded.load_avg,"
                 " state = excluded.state, started_at = excluded.started_at, heartbeat_at = excluded.heartbeat_at,"
                 " heartbeat_ms = excluded.heartbeat_ms",
             {Text(w.id), Text(w.host), Int(w.pid), Int(w.concurrency), Int(w.running), Real(w.load_avg), Text(w.state),
              Text(w.started_at), Text(NowRfc3339())}));
  // Rows of workers that died without removing theirs, once a day old: not kept forever.
  RA_ASSIGN_OR_RETURN(auto prune,
                      c.Exec(std::string("DELETE FROM workers WHERE heartbeat_ms < ") + kNowMs + " - 86400000"));
  return {};
}

Status RemoveWorker(Connection& c, std::string_view id) {
  RA_ASSIGN_OR_RETURN(auto r, c.Exec("DELETE FROM workers WHERE id = $1", {Text(id)}));
  return {};
}

Result<std::vector<WorkerRecord>> ListWorkers(Connection& c, double live_within_s) {
  RA_ASSIGN_OR_RETURN(auto r,
                      c.Exec(std::string("SELECT id, host, pid, concurrency, running, load_avg, state, started_at,"
                                         " heartbeat_at, ") +
                                 kNowMs + " - heartbeat_ms FROM workers WHERE heartbeat_ms >= " + kNowMs +
                                 " - $1::BIGINT ORDER BY host, id",
                             {Int(static_cast<std::int64_t>(live_within_s * 1000))}));
  std::vector<WorkerRecord> out;
  for (int i = 0; i < r.Count(); ++i) {
    out.push_back({r.Text(i, 0), r.Text(i, 1), r.Int(i, 2), static_cast<int>(r.Int(i, 3)),
                   static_cast<int>(r.Int(i, 4)), r.Real(i, 5), r.Text(i, 6), r.Text(i, 7), r.Text(i, 8),
                   static_cast<double>(r.Int(i, 9)) / 1000.0});
  }
  return out;
}

}  // namespace ra::service::pg
