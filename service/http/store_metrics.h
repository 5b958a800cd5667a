// The store's own metrics, read at scrape time (docs/operations.md, "Retention"), in the
// exposition format of metrics.h:
//
//   ra_store_size_bytes                        gauge (SQLite: the file's pages; PostgreSQL: our tables)
//   ra_store_free_bytes                        gauge (SQLite: free pages an incremental vacuum gives back)
//   ra_store_rows{table}                       gauge
//   ra_gc_last_run_timestamp_seconds           gauge (0: no GC pass ever ran on this store)
//   ra_gc_jobs_deleted_total                   counter (jobs deleted by GC passes on this store)
#pragma once

#include <string>

#include "service/store/job_retention.h"

namespace ra::service {

std::string RenderStoreMetrics(const StoreStats& stats);

}  // namespace ra::service
