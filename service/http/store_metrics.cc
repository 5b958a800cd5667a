#include "service/http/store_metrics.h"

#include <fmt/format.h>

namespace ra::service {

std::string RenderStoreMetrics(const StoreStats& s) {
  std::string out;
  auto line = [&out](std::string_view text) {
    out += text;
    out += '\n';
  };
  line("# HELP ra_store_size_bytes Bytes the store occupies (SQLite: the file's pages; PostgreSQL: its tables).");
  line("# TYPE ra_store_size_bytes gauge");
  line(fmt::format("ra_store_size_bytes {}", s.disk_bytes));
  line("# HELP ra_store_free_bytes Free bytes inside the store an incremental vacuum gives back (SQLite).");
  line("# TYPE ra_store_free_bytes gauge");
  line(fmt::format("ra_store_free_bytes {}", s.free_bytes));
  line("# HELP ra_store_rows Rows in each table of the store.");
  line("# TYPE ra_store_rows gauge");
  for (const TableRows& t : s.rows) line(fmt::format("ra_store_rows{{table=\"{}\"}} {}", t.table, t.rows));
  line("# HELP ra_gc_last_run_timestamp_seconds Unix time of the last GC pass on this store (0: never).");
  line("# TYPE ra_gc_last_run_timestamp_seconds gauge");
  line(fmt::format("ra_gc_last_run_timestamp_seconds {:.3f}", static_cast<double>(s.last_gc_ms) / 1000.0));
  line("# HELP ra_gc_jobs_deleted_total Jobs deleted by GC passes on this store.");
  line("# TYPE ra_gc_jobs_deleted_total counter");
  line(fmt::format("ra_gc_jobs_deleted_total {}", s.gc_deleted_total));
  return out;
}

}  // namespace ra::service
