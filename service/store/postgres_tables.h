// The PostgreSQL store's side tables — artifact reads, webhook outbox and workers — as
// free functions on one connection, kept out of postgres_store.cc, which delegates to these.
#pragma once

#include <string_view>
#include <vector>

#include "common/error.h"
#include "service/store/postgres_db.h"
#include "service/store/records.h"

namespace ra::service::pg {

// The database's clock in Unix ms: leases and heartbeats are judged by one clock, not by
// each host's.
inline constexpr const char* kNowMs = "(EXTRACT(EPOCH FROM clock_timestamp()) * 1000)::BIGINT";

Result<std::vector<ArtifactRecord>> ListArtifacts(Connection& c, std::string_view job_id);  // without data
Result<ArtifactRecord> GetArtifact(Connection& c, std::string_view id);
Result<ArtifactRecord> GetArtifactInfo(Connection& c, std::string_view id);  // without data
Result<std::string> ReadArtifactRange(Connection& c, std::string_view id, std::int64_t offset, std::int64_t length);

Result<WebhookRecord> InsertWebhook(Connection& c, std::string_view job_id, std::string_view url);
Result<std::vector<WebhookRecord>> DueWebhooks(Connection& c, std::int64_t now_ms, int limit);
Status RecordWebhookAttempt(Connection& c, const WebhookRecord& hook);
Result<std::vector<WebhookRecord>> ListWebhooks(Connection& c, std::string_view job_id);

Status PutWorker(Connection& c, const WorkerRecord& worker);
Status RemoveWorker(Connection& c, std::string_view id);
Result<std::vector<WorkerRecord>> ListWorkers(Connection& c, double live_within_s);

}  // namespace ra::service::pg
