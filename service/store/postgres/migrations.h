// The PostgreSQL dialect of the schema migrations (service/store/migrations.h). All of
// them run in one transaction under an advisory lock, so servers and workers starting
// together migrate once.
#pragma once

#include "common/error.h"
#include "service/store/migrations.h"
#include "service/store/postgres/db.h"

namespace ra::service::pg {

// Brings the database to LatestSchemaVersion(); returns the version it is at.
Result<int> ApplyMigrations(Connection& conn);
// Brings the database to `version` at most (a store of an older release, for the upgrade
// tests of tests/store/store_upgrade_test.cc); returns the version it is at.
Result<int> ApplyMigrationsUpTo(Connection& conn, int version);

}  // namespace ra::service::pg
