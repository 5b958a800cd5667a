// The tasks table on PostgreSQL (store.h's task calls), as free functions on one
// connection; postgres_store.cc delegates to these. A claim is one statement whose
// sub-select locks a claimable row with FOR UPDATE SKIP LOCKED, so claimers on many hosts
// pass each other instead of queueing on one row.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "common/error.h"
#include "service/store/postgres_db.h"
#include "service/store/records.h"

namespace ra::service::pg {

Status AddTasks(Connection& c, std::string_view job_id, const std::vector<NewTask>& tasks);
Result<std::optional<TaskRecord>> ClaimTask(Connection& c, const TaskClaim& claim);
Result<LeaseStatus> RenewTaskLease(Connection& c, std::string_view job_id, std::string_view key,
                                   std::string_view owner, double lease_s);
Status FinishTask(Connection& c, std::string_view job_id, std::string_view key, bool ok, const std::string& text);
Result<TaskCounts> CountTasks(Connection& c, std::string_view job_id);
Result<std::vector<TaskRecord>> ListTasks(Connection& c, std::string_view job_id);

}  // namespace ra::service::pg
