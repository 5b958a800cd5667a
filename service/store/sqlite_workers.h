// The workers table on SQLite (store.h's worker calls): kept out of sqlite_store.cc,
// which delegates to these.
#pragma once

#include <string_view>
#include <vector>

#include "common/error.h"
#include "service/store/connection_pool.h"
#include "service/store/records.h"

namespace ra::service::sqlite {

Status PutWorker(ConnectionPool& pool, const WorkerRecord& worker);
Status RemoveWorker(ConnectionPool& pool, std::string_view id);
Result<std::vector<WorkerRecord>> ListWorkers(ConnectionPool& pool, double live_within_s);

}  // namespace ra::service::sqlite
