// The SQLite dialect of the schema migrations (service/store/migrations.h): each runs once,
// in its own BEGIN IMMEDIATE transaction, so processes opening one file migrate it once.
#pragma once

#include "common/error.h"
#include "service/store/migrations.h"
#include "service/store/sqlite/db.h"

namespace ra::service::sqlite {

// Brings the database to LatestSchemaVersion(); returns the version it is at.
Result<int> ApplyMigrations(Connection& conn);
// Brings the database to `version` at most (a store of an older release: the upgrade
// fixtures of tests/fixtures/store/ are made with it); returns the version it is at.
Result<int> ApplyMigrationsUpTo(Connection& conn, int version);

}  // namespace ra::service::sqlite
