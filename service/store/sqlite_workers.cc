#include "service/store/sqlite_workers.h"

#include <chrono>

#include "service/store/time_util.h"

namespace ra::service::sqlite {
namespace {

constexpr std::int64_t kStaleWorkerMs = 24ll * 3600 * 1000;

std::int64_t NowMs() {
  return std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::system_clock::now().time_since_epoch())
      .count();
}

}  // namespace

Status PutWorker(ConnectionPool& pool, const WorkerRecord& w) {
  auto c = pool.Writer();
  RA_ASSIGN_OR_RETURN(
      auto q,
      c->Prepare(
          "INSERT INTO workers (id, host, pid, concurrency, running, load_avg, state, started_at, heartbeat_at,"
          " heartbeat_ms) VALUES (?, ?, ?, ?, ?, ?, ?, ?, ?, ?) ON CONFLICT (id) DO UPDATE SET host = excluded.host,"
          " pid = excluded.pid, concurrency = excluded.concurrency, running = excluded.running,"
          " load_avg = excluded.load_avg, state = excluded.state, started_at = excluded.started_at,"
          " heartbeat_at = excluded.heartbeat_at, heartbeat_ms = excluded.heartbeat_ms"));
  q->Bind(1, w.id).Bind(2, w.host).Bind(3, w.pid).Bind(4, std::int64_t{w.concurrency});
  q->Bind(5, std::int64_t{w.running}).Bind(6, w.load_avg).Bind(7, w.state).Bind(8, w.started_at);
  q->Bind(9, NowRfc3339()).Bind(10, NowMs());
  if (auto s = q->Run(); !s) return s;
  // Rows of workers that died without removing theirs, once a day old: not kept forever.
  RA_ASSIGN_OR_RETURN(auto prune, c->Prepare("DELETE FROM workers WHERE heartbeat_ms < ?"));
  prune->Bind(1, NowMs() - kStaleWorkerMs);
  return prune->Run();
}

Status RemoveWorker(ConnectionPool& pool, std::string_view id) {
  auto c = pool.Writer();
  RA_ASSIGN_OR_RETURN(auto q, c->Prepare("DELETE FROM workers WHERE id = ?"));
  q->Bind(1, id);
  return q->Run();
}

Result<std::vector<WorkerRecord>> ListWorkers(ConnectionPool& pool, double live_within_s) {
  auto c = pool.Reader();
  RA_ASSIGN_OR_RETURN(
      auto q,
      c->Prepare("SELECT id, host, pid, concurrency, running, load_avg, state, started_at, heartbeat_at, heartbeat_ms"
                 " FROM workers WHERE heartbeat_ms >= ? ORDER BY host, id"));
  const std::int64_t now = NowMs();
  q->Bind(1, now - static_cast<std::int64_t>(live_within_s * 1000));
  std::vector<WorkerRecord> out;
  for (;;) {
    RA_ASSIGN_OR_RETURN(auto row, q->Step());
    if (!row) break;
    const Statement& s = *q;
    out.push_back({s.Text(0), s.Text(1), s.Int(2), static_cast<int>(s.Int(3)), static_cast<int>(s.Int(4)), s.Double(5),
                   s.Text(6), s.Text(7), s.Text(8), static_cast<double>(now - s.Int(9)) / 1000.0});
  }
  return out;
}

}  // namespace ra::service::sqlite
