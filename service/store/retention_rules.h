// Which jobs retention may delete, once for both backends (docs/operations.md,
// "Retention"): never one that is queued or running, pinned, or that a later job builds
// on (its from_job). The SQL fragments say the same in the text both dialects read alike.
#pragma once

#include <string_view>

#include "common/error.h"
#include "service/store/records.h"

namespace ra::service {

// Whether `job` may be deleted; `used_by` is the id of a job whose from_job names it
// (empty: none). The errors name what to do about it.
Status MayDelete(const JobRecord& job, std::string_view used_by);

std::unexpected<Error> JobActive(std::string_view id, JobState state);
std::unexpected<Error> JobPinned(std::string_view id);
std::unexpected<Error> JobInUse(std::string_view id, std::string_view used_by);

// The bytes a job row `j` holds with its tasks and artifacts (text counted in characters:
// JSON is ASCII but for quoted names), the measure of GcCandidate::bytes and DataBytes.
inline constexpr const char* kJobBytesSql =
    "(length(j.config) + COALESCE(length(j.result), 0) + COALESCE(length(j.error), 0)"
    " + COALESCE((SELECT SUM(a.size) FROM artifacts a WHERE a.job_id = j.id), 0)"
    " + COALESCE((SELECT SUM(length(t.spec) + COALESCE(length(t.result), 0) + COALESCE(length(t.error), 0))"
    " FROM tasks t WHERE t.job_id = j.id), 0))";

// A job row `j` retention may delete (the rule of MayDelete, as a WHERE condition).
inline constexpr const char* kGcEligibleSql =
    "j.state IN ('succeeded', 'failed', 'cancelled') AND j.pinned = 0"
    " AND NOT EXISTS (SELECT 1 FROM jobs u WHERE u.from_job = j.id)";

// The tables a job's rows live in, children first: the order a delete takes.
inline constexpr const char* kJobChildTables[] = {"webhooks", "tasks", "artifacts", "job_rewards"};

// Every table of the schema, for StoreStats::rows.
inline constexpr const char* kStoreTables[] = {"rewards", "jobs", "job_rewards", "artifacts",
                                               "webhooks", "tasks", "workers"};

// The meta keys a GC pass records itself under.
inline constexpr const char* kMetaLastGc = "gc.last_ms";
inline constexpr const char* kMetaGcDeleted = "gc.deleted_total";

}  // namespace ra::service
