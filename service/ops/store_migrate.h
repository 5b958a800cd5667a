// `rewardaudit migrate --from DB --to DB`: every table of one store copied into another,
// SQLite or PostgreSQL either side, in batches that a killed run resumes, then checked
// table by table (docs/operations.md, "Moving to PostgreSQL").
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "common/error.h"

namespace ra::service::ops {

struct MigrateOptions {
  int batch = 500;              // rows per transaction on the destination
  bool upgrade_source = false;  // apply this build's migrations to an older source first
  // Test-only (`--fault-injection`): after this many batches committed by this run, stop
  // with kUnavailable "fault_stop", as a kill there would. 0: never.
  int fault_stop_after_batches = 0;
};

// One table at the end of a run.
struct TableCheck {
  std::string table;
  bool copied = true;              // false: a live-state table (IsLiveStateTable), left out
  std::int64_t source_rows = 0;
  std::int64_t destination_rows = 0;
  std::string source_sha256;       // TableDigest over the rows in primary-key order ("" when not copied)
  std::string destination_sha256;
  bool Matches() const { return !copied || (source_rows == destination_rows && source_sha256 == destination_sha256); }
};

struct MigrateReport {
  std::string from, to;  // as logs may show them
  int schema_version = 0;
  bool resumed = false;  // this run continued one that stopped
  std::vector<TableCheck> tables;
  bool ok = false;       // every table matches
};

// Refusals (kInvalidArgument / kConflict): the same store on both sides; a SQLite store a
// server holds ("store_locked", either side) or a PostgreSQL database another session is
// connected to; a source that is not a store, is older than this build without
// upgrade_source ("source_outdated") or newer ("store_too_new"); a destination that holds
// rows and is not a stopped migration of this source ("destination_not_empty"). A check
// that fails is a report with ok == false, not an error; the progress is then kept.
Result<MigrateReport> MigrateStore(const std::string& from, const std::string& to, const MigrateOptions& options);

}  // namespace ra::service::ops
