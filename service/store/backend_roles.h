// What each backend folder (sqlite/, postgres/) defines over its connection pool `Pool`:
// one role object per file, `StoreRoles<Pool>::Rewards` in rewards.cc and so on; its
// open.cc makes the pool and hands it to ComposeRoles.
#pragma once

#include <memory>
#include <utility>

#include "service/store/composed_store.h"

namespace ra::service {

template <class Pool>
struct StoreRoles {
  static std::unique_ptr<StoreHealth> Health(Pool& pool, int schema_version);
  static std::unique_ptr<RewardStore> Rewards(Pool& pool);
  static std::unique_ptr<JobQueue> Jobs(Pool& pool);
  static std::unique_ptr<JobLeases> Leases(Pool& pool);
  static std::unique_ptr<TaskQueue> Tasks(Pool& pool);
  static std::unique_ptr<ArtifactStore> Artifacts(Pool& pool);
  static std::unique_ptr<WebhookOutbox> Webhooks(Pool& pool);
  static std::unique_ptr<WorkerRegistry> Workers(Pool& pool);
  static std::unique_ptr<JobRetention> Retention(Pool& pool);
};

// A Store of the backend's roles over `pool`, which it keeps.
template <class Pool>
std::unique_ptr<Store> ComposeRoles(std::shared_ptr<Pool> pool, int schema_version) {
  using R = StoreRoles<Pool>;
  StoreParts parts;
  parts.health = R::Health(*pool, schema_version);
  parts.rewards = R::Rewards(*pool);
  parts.jobs = R::Jobs(*pool);
  parts.leases = R::Leases(*pool);
  parts.tasks = R::Tasks(*pool);
  parts.artifacts = R::Artifacts(*pool);
  parts.webhooks = R::Webhooks(*pool);
  parts.workers = R::Workers(*pool);
  parts.retention = R::Retention(*pool);
  parts.connections = std::move(pool);
  return ComposeStore(std::move(parts));
}

}  // namespace ra::service
