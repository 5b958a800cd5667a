// Retention (docs/operations.md, "Retention"): deleting finished jobs with everything that
// hangs off them, pinning the ones to keep, and what the store holds. Which job may go is
// retention_rules.h; the GC pass over this role is retention_gc.h.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "common/error.h"
#include "service/store/records.h"

namespace ra::service {

// A job retention may delete: finished, not pinned, no other job built on it.
struct GcCandidate {
  std::int64_t seq = 0;     // insertion order: candidates come oldest first
  std::string id;
  std::string kind;
  std::string finished_at;  // RFC 3339 UTC
  std::int64_t bytes = 0;   // what deleting it frees, counted like StoreStats::data_bytes
};

struct TableRows {
  std::string table;
  std::int64_t rows = 0;
};

struct StoreStats {
  std::int64_t disk_bytes = 0;        // SQLite: the file's pages; PostgreSQL: our tables with indexes and TOAST
  std::int64_t free_bytes = 0;        // SQLite: free pages inside the file (0 after an incremental vacuum); PostgreSQL: 0
  std::vector<TableRows> rows;        // per table, in schema order
  std::int64_t last_gc_ms = 0;        // Unix ms of the last GC pass that ran on this store; 0: never
  std::int64_t gc_deleted_total = 0;  // jobs deleted by GC passes on this store, ever
};

class JobRetention {
 public:
  virtual ~JobRetention() = default;

  // The job, its artifacts (its model among them), tasks, webhook deliveries and reward
  // links, in one transaction. kNotFound; kConflict "job_active" (queued or running),
  // "job_pinned", "job_in_use" (a later job's from_job names it).
  virtual Status DeleteJob(std::string_view id) = 0;
  // Deletes each of `ids` that retention may still delete, in one transaction; the rest
  // (pinned or used meanwhile, already gone) are skipped. Returns the ids deleted.
  virtual Result<std::vector<std::string>> DeleteJobs(const std::vector<std::string>& ids) = 0;
  // The job after setting its pin (any state). kNotFound.
  virtual Result<JobRecord> SetPinned(std::string_view id, bool pinned) = 0;
  // Up to `limit` candidates with seq > `after_seq`, oldest first.
  virtual Result<std::vector<GcCandidate>> GcCandidates(std::int64_t after_seq, int limit) = 0;
  // The characters of every job's config, result and error, its tasks' and its
  // artifacts' bytes: what the jobs hold, the measure --retention-max-store-mb limits.
  virtual Result<std::int64_t> DataBytes() = 0;
  virtual Result<StoreStats> Stats() = 0;
  // Records a GC pass that deleted `deleted` jobs (Stats' last_gc_ms, gc_deleted_total).
  virtual Status RecordGc(std::int64_t deleted) = 0;
  // Gives freed space back: SQLite's incremental vacuum (the file shrinks); with
  // `rewrite`, a store made before auto_vacuum was on is rewritten once with VACUUM so it
  // can. PostgreSQL: nothing (autovacuum makes deleted rows' space reusable).
  virtual Status ReclaimSpace(bool rewrite) = 0;
};

}  // namespace ra::service
