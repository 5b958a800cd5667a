// OpenPostgresStore: a fixed pool of connections to one database, migrated by the first,
// and the roles of this folder over them.
#include <algorithm>
#include <thread>
#include <vector>

#include "service/store/backend_roles.h"
#include "service/store/postgres/migrations.h"
#include "service/store/postgres/pool.h"

namespace ra::service {

Result<std::unique_ptr<Store>> OpenPostgresStore(const std::string& url, const PostgresOptions& options) {
  // All at once: a connection's start is mostly the server forking its backend, so
  // opening them one after another made a worker's start-up their sum.
  std::vector<Result<std::unique_ptr<pg::Connection>>> opened;
  for (int i = 0; i < std::max(1, options.connections); ++i) opened.emplace_back(std::unexpected(Error{}));
  {
    std::vector<std::jthread> openers;
    for (auto& slot : opened) openers.emplace_back([&slot, &url] { slot = pg::Connection::Open(url); });
  }
  std::vector<std::unique_ptr<pg::Connection>> conns;
  for (auto& c : opened) {
    if (!c) return std::unexpected(c.error());
    conns.push_back(std::move(*c));
  }
  auto version = pg::ApplyMigrations(*conns.front());
  if (!version) return std::unexpected(version.error());
  auto pool = std::make_shared<pg::Pool>(std::move(conns));
  return ComposeRoles(std::move(pool), LatestSchemaVersion());
}

}  // namespace ra::service
