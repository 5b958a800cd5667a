#include "service/store/retention_rules.h"

#include <string>

namespace ra::service {

Status MayDelete(const JobRecord& job, std::string_view used_by) {
  if (!IsFinal(job.state)) return JobActive(job.id, job.state);
  if (job.pinned) return JobPinned(job.id);
  if (!used_by.empty()) return JobInUse(job.id, used_by);
  return {};
}

std::unexpected<Error> JobActive(std::string_view id, JobState state) {
  return MakeError(ErrorKind::kConflict, "job_active",
                   "job '" + std::string(id) + "' is " + std::string(JobStateName(state)) +
                       ": cancel it first (POST /v1/jobs/" + std::string(id) + "/cancel), then delete it");
}

std::unexpected<Error> JobPinned(std::string_view id) {
  return MakeError(ErrorKind::kConflict, "job_pinned",
                   "job '" + std::string(id) + "' is pinned: unpin it first (DELETE /v1/jobs/" + std::string(id) +
                       "/pin)");
}

std::unexpected<Error> JobInUse(std::string_view id, std::string_view used_by) {
  return MakeError(ErrorKind::kConflict, "job_in_use",
                   "job '" + std::string(id) + "' is used by job '" + std::string(used_by) +
                       "' (its from_job): delete that job first");
}

}  // namespace ra::service
