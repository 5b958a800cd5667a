// The store's rows as records, once for both backends: the column lists every SELECT and
// RETURNING names, and the decoders that read a row in that order. `Row` is a backend's
// row view (sqlite::Statement, pg::Row) with Text(col), Int(col), Real(col) and
// OptionalReal(col); NULL text reads as "".
#pragma once

#include "service/store/records.h"

namespace ra::service {

inline constexpr const char* kJobColumns =
    "seq, id, kind, state, progress, eta_s, created_at, started_at, finished_at, config, "
    "config_hash, result, error, attempts, cancel_requested, crashes, lease_owner, pinned";
inline constexpr const char* kRewardColumns = "seq, id, name, source, params, spec, created_at";
inline constexpr const char* kArtifactColumns = "id, job_id, name, kind, content_type, size, created_at";
inline constexpr const char* kTaskColumns = "job_id, key, spec, state, owner, attempts, result, error";
inline constexpr const char* kWebhookColumns =
    "w.id, w.job_id, w.url, w.state, w.attempts, w.last_status, w.last_error, w.next_attempt_ms, "
    "w.created_at, w.updated_at, w.delivered_at";
// Followed by the heartbeat's age in ms, which each dialect computes with its own clock.
inline constexpr const char* kWorkerColumns = "id, host, pid, concurrency, running, load_avg, state, started_at, "
                                              "heartbeat_at";

template <class Row>
JobRecord DecodeJob(const Row& r) {
  return {r.Int(0), r.Text(1), r.Text(2), ParseJobState(r.Text(3)).value_or(JobState::kFailed),
          r.Real(4), r.OptionalReal(5), r.Text(6), r.Text(7), r.Text(8), r.Text(9), r.Text(10), r.Text(11),
          r.Text(12), static_cast<int>(r.Int(13)), r.Int(14) != 0, static_cast<int>(r.Int(15)), r.Text(16),
          r.Int(17) != 0};
}

template <class Row>
RewardRecord DecodeReward(const Row& r) {
  return RewardRecord{r.Int(0), r.Text(1), r.Text(2), r.Text(3), r.Text(4), r.Text(5), r.Text(6)};
}

// Without the bytes (`data` stays empty).
template <class Row>
ArtifactRecord DecodeArtifact(const Row& r) {
  return {r.Text(0), r.Text(1), r.Text(2), r.Text(3), r.Text(4), r.Int(5), r.Text(6), {}};
}

template <class Row>
TaskRecord DecodeTask(const Row& r) {
  return {r.Text(0), r.Text(1), r.Text(2), r.Text(3), r.Text(4), static_cast<int>(r.Int(5)), r.Text(6), r.Text(7)};
}

template <class Row>
WebhookRecord DecodeWebhook(const Row& r) {
  return {r.Text(0), r.Text(1), r.Text(2), r.Text(3), static_cast<int>(r.Int(4)), static_cast<int>(r.Int(5)),
          r.Text(6), r.Int(7), r.Text(8), r.Text(9), r.Text(10)};
}

template <class Row>
WorkerRecord DecodeWorker(const Row& r) {
  return {r.Text(0), r.Text(1), r.Int(2), static_cast<int>(r.Int(3)), static_cast<int>(r.Int(4)),
          r.Real(5), r.Text(6), r.Text(7), r.Text(8), static_cast<double>(r.Int(9)) / 1000.0};
}

}  // namespace ra::service
