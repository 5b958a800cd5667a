// Restart semantics with the real binary and real rank jobs: SIGTERM then restart on the
// same store ⇒ every job is there and finishes; SIGKILL during a running job ⇒ it is
// re-queued on restart and finishes; the database passes PRAGMA integrity_check.
#include <gtest/gtest.h>

#include <httplib.h>

#include <nlohmann/json.hpp>

#include "service/store/store.h"
#include "tests/service/server_process.h"
#include "tests/service/test_util.h"

namespace ra::service {
namespace {

using nlohmann::json;
using testing::ServerProcess;

// A rank job of roughly a second on one thread (less work under sanitizers).
json RankJob(int tag) {
  const bool small = testing::Sanitized();
  return {{"kind", "rank"},
          {"rewards", {{{"name", "r5"}, {"source", "off_track ? -1 : 1"}}, {{"name", "keep"}, {"source", "1 - abs(d)"}}}},
          {"tracks", {{"seed", tag * 10}, {"count", small ? 1 : 3}}},
          {"mcts", {{"iterations", small ? 10 : 60}, {"depth", 20}}},
          {"env", {{"max_steps", small ? 100 : 400}}},
          {"references", false}};
}

json Get(int port, const std::string& path) {
  httplib::Client c("127.0.0.1", port);
  c.set_read_timeout(70, 0);
  auto r = c.Get(path.c_str());
  if (!r) return nullptr;
  return json::parse(r->body, nullptr, false);
}

std::string Submit(int port, const json& body) {
  httplib::Client c("127.0.0.1", port);
  auto r = c.Post("/v1/jobs", body.dump(), "application/json");
  EXPECT_TRUE(r && r->status == 202) << (r ? r->body : "no response");
  return r ? json::parse(r->body, nullptr, false).value("id", "") : "";
}

std::string WaitFinal(int port, const std::string& id, int rounds = 12) {
  std::string state;
  for (int i = 0; i < rounds; ++i) {
    state = Get(port, "/v1/jobs/" + id + "?wait=10").value("state", "");
    if (state == "succeeded" || state == "failed" || state == "cancelled") break;
  }
  return state;
}

void ExpectIntact(const std::string& db) {
  auto store = OpenSqliteStore(db);
  ASSERT_TRUE(store);
  EXPECT_EQ(*(*store)->IntegrityCheck(), "ok");
}

TEST(Restart, SigtermThenRestartEveryJobFinishes) {
  testing::TempDir dir;
  const std::string db = dir.File("r.db"), log = dir.File("server.log");
  std::vector<std::string> ids;
  {
    ServerProcess p(db, log, {"--workers", "1", "--shutdown-grace", "0"});
    ASSERT_GT(p.port(), 0);
    for (int i = 0; i < 4; ++i) ids.push_back(Submit(p.port(), RankJob(i)));
    ASSERT_TRUE(testing::WaitUntil([&] { return Get(p.port(), "/v1/jobs/" + ids[0]).value("state", "") == "running"; },
                                   std::chrono::seconds(10)));
    EXPECT_EQ(p.Terminate(), 0);
  }
  ExpectIntact(db);
  ServerProcess q(db, log, {"--workers", "2"});
  ASSERT_GT(q.port(), 0);
  for (const auto& id : ids) EXPECT_EQ(WaitFinal(q.port(), id), "succeeded") << id;
  auto listed = Get(q.port(), "/v1/jobs?kind=rank");
  EXPECT_EQ(listed["jobs"].size(), ids.size());
  auto first = Get(q.port(), "/v1/jobs/" + ids[0]);
  EXPECT_EQ(first["result"]["ranking"].size(), 2u);
  EXPECT_EQ(q.Terminate(), 0);
  ExpectIntact(db);
}

TEST(Restart, KilledDuringARunningJobIsRequeuedAndFinishes) {
  testing::TempDir dir;
  const std::string db = dir.File("k.db"), log = dir.File("server.log");
  std::string id;
  {
    ServerProcess p(db, log, {"--workers", "1"});
    ASSERT_GT(p.port(), 0);
    id = Submit(p.port(), RankJob(7));
    ASSERT_TRUE(testing::WaitUntil([&] { return Get(p.port(), "/v1/jobs/" + id).value("state", "") == "running"; },
                                   std::chrono::seconds(10)));
    p.Kill();
  }
  {
    auto store = OpenSqliteStore(db);
    ASSERT_TRUE(store);
    EXPECT_EQ((*store)->GetJob(id)->state, JobState::kRunning);  // left running by the crash
    EXPECT_EQ(*(*store)->IntegrityCheck(), "ok");
  }
  ServerProcess q(db, log, {"--workers", "1"});
  ASSERT_GT(q.port(), 0);
  EXPECT_EQ(WaitFinal(q.port(), id), "succeeded");
  auto job = Get(q.port(), "/v1/jobs/" + id);
  EXPECT_EQ(job["attempts"], 2);
  EXPECT_EQ(q.Terminate(), 0);
  ExpectIntact(db);
}

}  // namespace
}  // namespace ra::service
