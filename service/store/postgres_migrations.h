// Schema migrations of the PostgreSQL store: the same versions, descriptions and tables
// as SQLite's (migrations.cc), in PostgreSQL's types (identity keys, DOUBLE PRECISION —
// PostgreSQL's REAL is single precision —, BYTEA). All of them run in one transaction
// under an advisory lock, so servers and workers starting together migrate once.
#pragma once

#include "common/error.h"
#include "service/store/postgres_db.h"

namespace ra::service {

// Brings the database to LatestSchemaVersion(); returns the version it is at.
Result<int> ApplyPostgresMigrations(pg::Connection& conn);

}  // namespace ra::service
