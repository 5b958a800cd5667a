// A Store made of one object per role (docs/store.md): each backend builds its role
// objects over one shared connection pool, and this class answers the whole Store
// interface by handing each call to the role that owns it.
#pragma once

#include <memory>

#include "service/store/store.h"

namespace ra::service {

struct StoreParts {
  std::shared_ptr<void> connections;  // the pool the roles use; declared first, so destroyed last
  std::unique_ptr<StoreHealth> health;
  std::unique_ptr<RewardStore> rewards;
  std::unique_ptr<JobQueue> jobs;
  std::unique_ptr<JobLeases> leases;
  std::unique_ptr<TaskQueue> tasks;
  std::unique_ptr<ArtifactStore> artifacts;
  std::unique_ptr<WebhookOutbox> webhooks;
  std::unique_ptr<WorkerRegistry> workers;
  std::unique_ptr<JobRetention> retention;
};

// Every part must be set.
std::unique_ptr<Store> ComposeStore(StoreParts parts);

}  // namespace ra::service
