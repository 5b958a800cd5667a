// The store seam (docs/service.md, docs/store.md): everything the service keeps, as one
// interface per role its callers use. Every mutating call is one transaction; job
// claiming is one atomic statement, so several processes may share a store.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "common/error.h"
#include "service/store/artifact_store.h"
#include "service/store/job_leases.h"
#include "service/store/job_retention.h"
#include "service/store/job_queue.h"
#include "service/store/records.h"
#include "service/store/reward_store.h"
#include "service/store/store_health.h"
#include "service/store/task_queue.h"
#include "service/store/webhook_outbox.h"
#include "service/store/worker_registry.h"

namespace ra::service {

// Every role at once, for the code that wires the service together (service.h, the
// worker process) and the contract test; a caller that needs one concern takes that role.
class Store : public StoreHealth,
              public RewardStore,
              public JobQueue,
              public JobLeases,
              public TaskQueue,
              public ArtifactStore,
              public WebhookOutbox,
              public WorkerRegistry,
              public JobRetention {
 public:
  using JobLeases::ClaimNextJob;
  using JobLeases::RecoverAbandoned;
};

struct SqliteOptions {
  int busy_timeout_ms = 5000;  // wait this long for another process's write lock
  int read_connections = 4;    // pooled read-only connections (WAL lets them run alongside the writer)
};

// Opens (creating when missing) the SQLite file at `path`, enables WAL and applies the
// schema migrations. ":memory:" is not supported (the pool needs a shared file).
Result<std::unique_ptr<Store>> OpenSqliteStore(const std::string& path,
                                               const SqliteOptions& options = {});

struct PostgresOptions {
  int connections = 4;  // pooled connections (each a server backend process)
};

// Connects to the PostgreSQL database at `url` (postgresql://USER@HOST:PORT/DB) and
// applies the schema migrations. kInvalidArgument "bad_store_url" for a URL libpq cannot
// read, kUnavailable "store_unreachable" when no server answers.
Result<std::unique_ptr<Store>> OpenPostgresStore(const std::string& url, const PostgresOptions& options = {});

// Whether `db` names a PostgreSQL database (postgresql:// or postgres://) rather than a
// SQLite file.
bool IsPostgresUrl(std::string_view db);

// `db` for logs: a PostgreSQL URL's password replaced by "***".
std::string RedactedStore(std::string_view db);

// Whether `db` is a SQLite URI file name (`file:…`). They are refused (CheckStoreName) and
// disabled inside SQLite (sqlite/db.h DisableUris): see docs/service.md, "One server per
// store". A file really named `file:x.db` is reachable as `./file:x.db`.
bool IsSqliteUri(std::string_view db);
// The file a SQLite URI names, as SQLite would read it (authority "" or "localhost",
// query and fragment dropped, %XX decoded); only to name a server already using it.
std::string SqliteUriPath(std::string_view uri);
// The absolute name of the file SQLite opens for the store path `path` (created when
// missing, as the store would be): what the server lock must lock.
Result<std::string> SqliteFileName(const std::string& path);
// kInvalidArgument "bad_store_url" for an unknown URL scheme or a SQLite URI file name.
Status CheckStoreName(std::string_view db);

// The store `db` names: a PostgreSQL URL or a SQLite file path. `connections` sizes the
// pool (SQLite: read connections).
Result<std::unique_ptr<Store>> OpenStore(const std::string& db, int connections);

}  // namespace ra::service
