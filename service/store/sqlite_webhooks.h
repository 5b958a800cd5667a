// The webhook outbox on SQLite (store.h's webhook calls): kept out of sqlite_store.cc,
// which delegates to these.
#pragma once

#include <string_view>
#include <vector>

#include "common/error.h"
#include "service/store/connection_pool.h"
#include "service/store/records.h"

namespace ra::service::sqlite {

Result<WebhookRecord> InsertWebhook(ConnectionPool& pool, std::string_view job_id, std::string_view url);
Result<std::vector<WebhookRecord>> DueWebhooks(ConnectionPool& pool, std::int64_t now_ms, int limit);
Status RecordWebhookAttempt(ConnectionPool& pool, const WebhookRecord& hook);
Result<std::vector<WebhookRecord>> ListWebhooks(ConnectionPool& pool, std::string_view job_id);

}  // namespace ra::service::sqlite
