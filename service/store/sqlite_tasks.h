// The tasks table on SQLite (store.h's task calls): kept out of sqlite_store.cc, which
// delegates to these. Claims are single statements on the one writer connection, so
// processes sharing the file never take the same task.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "common/error.h"
#include "service/store/connection_pool.h"
#include "service/store/records.h"

namespace ra::service::sqlite {

Status AddTasks(ConnectionPool& pool, std::string_view job_id, const std::vector<NewTask>& tasks);
Result<std::optional<TaskRecord>> ClaimTask(ConnectionPool& pool, const TaskClaim& claim);
Result<LeaseStatus> RenewTaskLease(ConnectionPool& pool, std::string_view job_id, std::string_view key,
                                   std::string_view owner, double lease_s);
Status FinishTask(ConnectionPool& pool, std::string_view job_id, std::string_view key, bool ok,
                  const std::string& text);
Result<TaskCounts> CountTasks(ConnectionPool& pool, std::string_view job_id);
Result<std::vector<TaskRecord>> ListTasks(ConnectionPool& pool, std::string_view job_id);
// Inside the caller's transaction on `c`: the finished job's tasks go.
Status DeleteTasks(Connection& c, std::string_view job_id);

}  // namespace ra::service::sqlite
