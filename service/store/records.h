// Plain records the store keeps: reward specs, jobs and their artifacts. JSON payloads
// (configs, results, audits) travel as canonical JSON text so the store never parses them
// and the HTTP layer can splice them into responses without re-serialising.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace ra::service {

// queued → running → succeeded | failed | cancelled (running → queued on restart).
enum class JobState { kQueued, kRunning, kSucceeded, kFailed, kCancelled };

std::string_view JobStateName(JobState state);
std::optional<JobState> ParseJobState(std::string_view name);
inline bool IsFinal(JobState s) {
  return s == JobState::kSucceeded || s == JobState::kFailed || s == JobState::kCancelled;
}

struct RewardRecord {
  std::int64_t seq = 0;     // insertion order (pagination key)
  std::string id;           // "rwd_" + 16 hex digits
  std::string name;         // unique
  std::string source;       // the DSL text as submitted
  std::string params_json;  // parameter overrides, JSON object text
  std::string spec_json;    // compiled description + static audit, JSON object text
  std::string created_at;   // RFC 3339 UTC
};

struct RewardInsert {
  RewardRecord record;
  bool created = false;  // false: the same name and source already existed
};

struct RewardPage {
  std::vector<RewardRecord> rewards;  // oldest first
  std::int64_t next_after_seq = 0;    // 0: no further page
};

struct JobRecord {
  std::int64_t seq = 0;              // insertion order (pagination key)
  std::string id;                    // "job_" + 16 hex digits
  std::string kind;                  // rank | train | mpc | tune
  JobState state = JobState::kQueued;
  double progress = 0;               // 0..1
  std::optional<double> eta_s;       // estimated seconds left while running
  std::string created_at;            // RFC 3339 UTC
  std::string started_at;            // empty until first claimed
  std::string finished_at;           // empty until final
  std::string config_json;           // the normalised config, JSON object text
  std::string config_hash;           // hash of the canonical config (cache key)
  std::string result_json;           // empty unless succeeded
  std::string error_json;            // empty unless failed / cancelled
  int attempts = 0;                  // times claimed by a worker
  bool cancel_requested = false;     // a cancel arrived while running
  int crashes = 0;                   // attempts that ended without an outcome (crash, lost lease, restart)
  std::string lease_owner;           // worker holding the running job's lease; empty otherwise
  bool pinned = false;               // kept by retention (job_retention.h) until unpinned
};

// A claim under a lease: the worker must renew it (heartbeat) before it expires, or the
// job goes back to the queue (or fails after too many crashes). Empty owner: no lease
// (in-process workers, which die with the server and are recovered at start-up).
struct LeaseRequest {
  std::string owner;    // unique per worker process ("w<pid>-<slot>-<n>")
  double lease_s = 0;   // lease length, s; 0 = none
};

struct LeaseStatus {
  bool held = false;              // the job still runs under this owner's lease
  bool cancel_requested = false;  // a cancel arrived meanwhile
};

// What became of a running job whose attempt ended without an outcome.
struct AbandonedJob {
  std::string job_id;
  std::string owner;        // the lease holder it was taken from
  JobState state = JobState::kQueued;  // queued again, or failed after max_attempts
  int crashes = 0;
};

struct NewJob {
  std::string id;
  std::string kind;
  std::string config_json;
  std::string config_hash;
  std::vector<std::string> reward_ids;  // stored specs the job uses (blocks their DELETE)
  std::string from_job;                 // the job whose result this one builds on (keeps it from retention)
};

struct ArtifactRecord {
  std::string id;            // "art_" + 16 hex digits
  std::string job_id;
  std::string name;          // file-like name, unique per job ("ranking.csv")
  std::string kind;          // model | trajectory | tree | report
  std::string content_type;  // MIME type served with it
  std::int64_t size = 0;     // bytes
  std::string created_at;
  std::string data;          // contents; empty when listed without data
};

struct JobFilter {
  std::optional<JobState> state;
  std::string kind;             // empty: any
  int limit = 50;
  std::int64_t before_seq = 0;  // 0: from the newest
};

// Pages are read with limit + 1 rows: an extra row says a next page exists, starting after
// the last row kept. Drops the extra row and returns that cursor (0: no further page).
template <class Row>
std::int64_t TrimPage(std::vector<Row>& rows, int limit) {
  if (static_cast<int>(rows.size()) <= limit) return 0;
  rows.pop_back();
  return rows.back().seq;
}

struct JobPage {
  std::vector<JobRecord> jobs;       // newest first
  std::int64_t next_before_seq = 0;  // 0: no further page
};

// What a worker writes when a job ends: state, result or error, artifacts, together.
struct JobOutcome {
  JobState state = JobState::kSucceeded;
  std::string result_json;
  std::string error_json;
  std::vector<ArtifactRecord> artifacts;  // ids and created_at filled by the store
  std::string lease_owner;  // when set, written only while this owner holds the lease (fencing)
};

// A webhook delivery of a job's end (docs/service.md, "Webhooks"): pending until the job
// is final and a POST got a 2xx (delivered) or the attempts ran out (failed).
struct WebhookRecord {
  std::string id;                  // "whk_" + 16 hex digits
  std::string job_id;
  std::string url;                 // validated against the allowlist at submission
  std::string state = "pending";   // pending | delivered | failed
  int attempts = 0;                // POSTs made so far
  int last_status = 0;             // HTTP status of the last attempt; 0: none or no response
  std::string last_error;          // transport error of the last attempt (empty when it answered)
  std::int64_t next_attempt_ms = 0;  // Unix ms before which no attempt is made
  std::string created_at;
  std::string updated_at;
  std::string delivered_at;        // empty unless delivered
};

// A job's unit of work (a candidate's episodes on a chunk of tracks …), claimed by any
// worker under a lease like a job; `key` names it within its job, so a job that runs
// again (its coordinator died) finds the tasks already done.
struct NewTask {
  std::string key;
  std::string spec_json;
};

struct TaskRecord {
  std::string job_id;
  std::string key;
  std::string spec_json;
  std::string state;        // queued | running | done | failed
  std::string owner;        // lease holder while running
  int attempts = 0;         // times claimed
  std::string result_json;  // when done
  std::string error_json;   // when failed
};

struct TaskClaim {
  std::string job_id;      // empty: a task of any running job, oldest job first
  std::string owner;       // lease owner (a worker slot)
  double lease_s = 30;     // lease length, s
  int max_attempts = 3;    // a task whose lease lapsed this often fails instead ("crashed N times")
};

struct TaskCounts {
  int total = 0, queued = 0, running = 0, done = 0, failed = 0;

  // Adds `n` tasks in `state` (a row of SELECT state, COUNT(*) … GROUP BY state).
  void Add(std::string_view state, int n) {
    total += n;
    if (state == "queued") queued += n;
    if (state == "running") running += n;
    if (state == "done") done += n;
    if (state == "failed") failed += n;
  }
};

// A worker process as it last reported itself (heartbeat); /v1/workers lists the live ones.
struct WorkerRecord {
  std::string id;            // stable worker id (--worker-id, default "<host>-<pid>")
  std::string host;          // hostname it runs on
  std::int64_t pid = 0;
  int concurrency = 1;       // jobs it runs at once
  int running = 0;           // jobs it runs now
  double load_avg = 0;       // the host's 1-minute load average
  std::string state = "running";  // running | draining
  std::string started_at;    // RFC 3339 UTC
  std::string heartbeat_at;  // RFC 3339 UTC, the last report
  double heartbeat_age_s = 0;  // seconds since that report, by the store's clock
};

enum class CancelOutcome {
  kCancelled,  // it was queued: now cancelled
  kRequested,  // it is running: flagged; the worker stops it
};

struct JobCount {
  std::string kind;
  JobState state;
  std::int64_t count = 0;
};

}  // namespace ra::service
