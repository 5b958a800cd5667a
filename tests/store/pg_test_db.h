// The throw-away PostgreSQL cluster the store tests run against: started by the CTest
// fixture pg_cluster_start (tests/pg/pg_cluster.sh), which writes its URL to
// $RA_TEST_PG_STATE/url — or, when no PostgreSQL is installed, the reason to
// $RA_TEST_PG_STATE/unavailable, and the tests skip saying so.
#pragma once

#include <optional>
#include <string>

namespace ra::service::testing {

struct PgCluster {
  std::string url;          // postgresql://ra@127.0.0.1:PORT/rewardaudit
  std::string unavailable;  // why there is none (url empty)
};

// The cluster of the CTest fixture (or the one $RA_TEST_PG_STATE names).
PgCluster SharedPgCluster();
// The cluster pg_cluster.sh started with `state_dir`.
PgCluster ReadPgCluster(const std::string& state_dir);

// A fresh, empty database on `cluster_url`'s server: its URL; dropped by DropPgDatabase.
std::optional<std::string> CreatePgDatabase(const std::string& cluster_url, std::string* error);
void DropPgDatabase(const std::string& cluster_url, const std::string& db_url);

// Runs tests/pg/pg_cluster.sh `command` on `state_dir` (a cluster of a test's own).
int PgClusterScript(const std::string& command, const std::string& state_dir);

}  // namespace ra::service::testing
