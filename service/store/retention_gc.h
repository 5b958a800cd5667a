// One garbage-collection pass over the store (docs/operations.md, "Retention"): finished
// jobs older than the age limit go first, then the oldest until what the jobs hold is
// under the size limit; never one retention_rules.h protects. Deletes go in batches, one
// transaction each, so a pass never holds the store for long. `rewardaudit gc` runs one
// pass; `serve` runs one every --retention-interval (service/retention_loop.h).
#pragma once

#include <chrono>
#include <cstdint>
#include <vector>

#include "common/error.h"
#include "service/store/job_retention.h"

namespace ra::service {

struct RetentionPolicy {
  double max_age_days = 0;        // finished jobs older than this go; 0 = no age limit
  std::int64_t max_store_mb = 0;  // oldest jobs go until DataBytes is under this, MiB; 0 = no size limit
  bool Off() const { return max_age_days <= 0 && max_store_mb <= 0; }
};

struct GcOptions {
  RetentionPolicy policy;
  bool dry_run = false;  // choose, delete nothing, record nothing
  bool rewrite = false;  // SQLite: VACUUM once a store made before incremental vacuum (ReclaimSpace)
  int batch = 100;       // jobs per delete transaction
  std::chrono::system_clock::time_point now = std::chrono::system_clock::now();
};

struct GcReport {
  std::vector<GcCandidate> deleted;  // oldest first; with dry_run, what would be deleted
  std::int64_t freed_bytes = 0;      // their GcCandidate::bytes
  std::int64_t data_bytes_before = 0;
  std::int64_t disk_bytes_before = 0;
  std::int64_t disk_bytes_after = 0;  // after the deletes and ReclaimSpace (dry run: unchanged)
};

Result<GcReport> RunGc(JobRetention& store, const GcOptions& options);

}  // namespace ra::service
