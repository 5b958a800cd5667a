#include "service/store/retention_gc.h"

#include <string>
#include <unordered_set>

#include "service/store/time_util.h"

namespace ra::service {
namespace {

// Walks the candidates oldest first, a page at a time, handing `choose` each one, until
// they run out or `done()`; the chosen ones of a page are deleted (unless a dry run)
// before the next page is read.
template <class Choose, class Done>
Status Sweep(JobRetention& store, const GcOptions& o, GcReport& report, Choose&& choose, Done&& done) {
  std::int64_t after = 0;
  while (!done()) {
    RA_ASSIGN_OR_RETURN(auto page, store.GcCandidates(after, o.batch));
    if (page.empty()) return {};
    after = page.back().seq;
    std::vector<GcCandidate> picked;
    for (const GcCandidate& c : page) {
      if (choose(c)) picked.push_back(c);
    }
    if (picked.empty()) continue;
    if (o.dry_run) {
      for (auto& c : picked) {
        report.freed_bytes += c.bytes;
        report.deleted.push_back(std::move(c));
      }
      continue;
    }
    std::vector<std::string> ids;
    for (const auto& c : picked) ids.push_back(c.id);
    RA_ASSIGN_OR_RETURN(const auto gone, store.DeleteJobs(ids));
    const std::unordered_set<std::string> deleted(gone.begin(), gone.end());
    for (auto& c : picked) {
      if (!deleted.contains(c.id)) continue;  // pinned or used since it was listed
      report.freed_bytes += c.bytes;
      report.deleted.push_back(std::move(c));
    }
  }
  return {};
}

}  // namespace

Result<GcReport> RunGc(JobRetention& store, const GcOptions& o) {
  GcReport report;
  RA_ASSIGN_OR_RETURN(report.data_bytes_before, store.DataBytes());
  RA_ASSIGN_OR_RETURN(const StoreStats before, store.Stats());
  report.disk_bytes_before = before.disk_bytes;
  const RetentionPolicy& p = o.policy;
  // A dry run deletes nothing, so the size sweep must not choose a job twice.
  std::unordered_set<std::string> chosen;
  if (p.max_age_days > 0) {
    const auto age = std::chrono::duration_cast<std::chrono::system_clock::duration>(
        std::chrono::duration<double>(p.max_age_days * 86400.0));
    const std::string cutoff = FormatRfc3339(o.now - age);  // fixed-width text: compares like the times
    RA_TRY(Sweep(store, o, report, [&](const GcCandidate& c) {
      if (c.finished_at.empty() || c.finished_at >= cutoff) return false;
      chosen.insert(c.id);
      return true;
    }, [] { return false; }));
  }
  if (p.max_store_mb > 0) {
    const std::int64_t limit = p.max_store_mb * 1024 * 1024;
    // Counted as chosen, not as deleted: a page's choices are deleted after it is read.
    std::int64_t held = report.data_bytes_before - report.freed_bytes;
    RA_TRY(Sweep(store, o, report, [&](const GcCandidate& c) {
      if (held <= limit || chosen.contains(c.id)) return false;
      chosen.insert(c.id);
      held -= c.bytes;
      return true;
    }, [&] { return held <= limit; }));
  }
  report.disk_bytes_after = report.disk_bytes_before;
  if (o.dry_run) return report;
  if (!report.deleted.empty() || o.rewrite) RA_TRY(store.ReclaimSpace(o.rewrite));
  RA_TRY(store.RecordGc(static_cast<std::int64_t>(report.deleted.size())));
  RA_ASSIGN_OR_RETURN(const StoreStats after, store.Stats());
  report.disk_bytes_after = after.disk_bytes;
  return report;
}

}  // namespace ra::service
