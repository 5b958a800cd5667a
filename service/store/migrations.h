// Schema migrations, versioned in code. Each migration runs once, in its own
// transaction, and is recorded in schema_migrations; a database written by a newer
// version (higher schema version than we know) is refused rather than guessed at.
// The SQL sticks to what PostgreSQL also accepts, apart from INTEGER PRIMARY KEY.
#pragma once

#include <span>

#include "common/error.h"
#include "service/store/sqlite_db.h"

namespace ra::service {

struct Migration {
  int version;              // 1, 2, … in order
  const char* description;  // one line, stored with the applied row
  const char* sql;          // one or more statements
};

std::span<const Migration> Migrations();
int LatestSchemaVersion();

// Brings the database to LatestSchemaVersion(); returns the version it is at.
Result<int> ApplyMigrations(sqlite::Connection& conn);

}  // namespace ra::service
