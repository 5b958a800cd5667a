// The fixture of the store's parameterised suites (store_contract_test.cc,
// store_retention_test.cc): a fresh store per test, SQLite on a temp file or PostgreSQL on
// a fresh database of the throw-away test cluster (skipped without one).
#pragma once

#include <gtest/gtest.h>

#include <atomic>
#include <memory>
#include <string>

#include "service/store/store.h"
#include "tests/service/test_util.h"
#include "tests/store/pg_test_db.h"

namespace ra::service {

class StoreFixture : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override {
    if (GetParam() == "postgresql") {
      const testing::PgCluster cluster = testing::SharedPgCluster();
      if (cluster.url.empty()) GTEST_SKIP() << "PostgreSQL store tests skipped: " << cluster.unavailable;
      cluster_url_ = cluster.url;
      std::string error;
      auto db = testing::CreatePgDatabase(cluster_url_, &error);
      ASSERT_TRUE(db) << error;
      db_ = *db;
    } else {
      db_ = dir_.File("t.db");
    }
    store_ = Open();
    ASSERT_TRUE(store_);
  }
  void TearDown() override {
    store_.reset();
    if (!cluster_url_.empty() && !db_.empty()) testing::DropPgDatabase(cluster_url_, db_);
  }

  // Another connection to the same store (another process, a restart).
  std::unique_ptr<Store> Open(int connections = 2) {
    auto s = OpenStore(db_, connections);
    EXPECT_TRUE(s.has_value()) << (s ? "" : s.error().message);
    return s ? std::move(*s) : nullptr;
  }

  static NewJob Job(std::string kind = "rank", std::string config = R"({"a":1})") {
    static std::atomic<int> n{0};
    return NewJob{"job_c" + std::to_string(++n), std::move(kind), std::move(config), "h1", {}, ""};
  }

  testing::TempDir dir_;
  std::string cluster_url_, db_;
  std::unique_ptr<Store> store_;
};

}  // namespace ra::service
