// Retention over real HTTP (docs/operations.md, "Retention"): DELETE /v1/jobs/{id} and the
// pin with their codes and the token, a model gone with its job, `rewardaudit gc` against
// a serving store (the done-when: /metrics shows the store shrink after gc), and
// the server's own periodic pass.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <string>
#include <sys/wait.h>

#include "tests/service/test_server.h"

namespace ra::service {
namespace {

using nlohmann::json;
using testing::Json;
using testing::TestServer;

constexpr const char* kJson = "application/json";

// The value of the unlabelled sample `name` in a /metrics text; -1 when absent.
double Metric(const std::string& text, const std::string& name) {
  const std::string key = "\n" + name + " ";
  const auto at = text.find(key);
  if (at == std::string::npos) return -1;
  return std::stod(text.substr(at + key.size()));
}

double Scrape(httplib::Client& c, const std::string& name) {
  auto r = c.Get("/metrics");
  EXPECT_TRUE(r && r->status == 200);
  return r ? Metric(r->body, name) : -1;
}

struct Cli {
  int exit_code;
  std::string out;
};

Cli RunRewardaudit(const std::string& args) {
  FILE* pipe = popen((std::string(RA_REWARDAUDIT_BIN) + " " + args + " 2>&1").c_str(), "r");
  EXPECT_NE(pipe, nullptr);
  std::string out;
  std::array<char, 4096> buf{};
  for (std::size_t n; (n = fread(buf.data(), 1, buf.size(), pipe)) > 0;) out.append(buf.data(), n);
  const int status = pclose(pipe);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

TEST(Retention, DeleteAndPinAnswerWithTheirCodesAndNeedTheToken) {
  TestServer s({.token = "s3cret"});
  auto c = s.Client();
  const httplib::Headers auth = {{"Authorization", "Bearer s3cret"}};
  c.set_default_headers(auth);
  const std::string id = testing::SubmitJob(c, {{"kind", "test"}, {"duration_ms", 1}})["id"];
  ASSERT_EQ(testing::WaitForJob(c, id)["state"], "succeeded");
  const std::string path = "/v1/jobs/" + id;
  EXPECT_FALSE(Json(c.Get(path.c_str()))["pinned"].get<bool>());

  httplib::Client anon = s.Client();
  EXPECT_EQ(anon.Delete(path.c_str())->status, 401);
  EXPECT_EQ(anon.Post((path + "/pin").c_str(), "", kJson)->status, 401);
  EXPECT_EQ(anon.Delete((path + "/pin").c_str())->status, 401);

  auto pin = c.Post((path + "/pin").c_str(), "", kJson);
  ASSERT_TRUE(pin);
  EXPECT_EQ(pin->status, 200) << pin->body;
  EXPECT_TRUE(Json(pin)["pinned"].get<bool>());
  EXPECT_TRUE(Json(c.Get(path.c_str()))["pinned"].get<bool>());
  auto pinned = c.Delete(path.c_str());
  EXPECT_EQ(pinned->status, 409);
  EXPECT_EQ(Json(pinned)["error"]["code"], "job_pinned");
  auto unpin = c.Delete((path + "/pin").c_str());
  EXPECT_EQ(unpin->status, 200);
  EXPECT_FALSE(Json(unpin)["pinned"].get<bool>());

  auto gone = c.Delete(path.c_str());
  ASSERT_TRUE(gone);
  EXPECT_EQ(gone->status, 200) << gone->body;
  EXPECT_EQ(Json(gone), (json{{"id", id}, {"deleted", true}}));
  EXPECT_EQ(c.Get(path.c_str())->status, 404);
  EXPECT_EQ(c.Get((path + "/artifacts").c_str())->status, 404);
  EXPECT_EQ(c.Delete(path.c_str())->status, 404);
  EXPECT_EQ(c.Post((path + "/pin").c_str(), "", kJson)->status, 404);

  // A running job: cancel it first, as the answer says.
  const std::string busy = testing::SubmitJob(c, {{"kind", "test"}, {"duration_ms", 30000}})["id"];
  const std::string busy_path = "/v1/jobs/" + busy;
  ASSERT_TRUE(testing::WaitUntil([&] { return Json(c.Get(busy_path.c_str()))["state"] == "running"; },
                                 std::chrono::seconds(20)));
  auto active = c.Delete(busy_path.c_str());
  EXPECT_EQ(active->status, 409);
  EXPECT_EQ(Json(active)["error"]["code"], "job_active");
  EXPECT_NE(Json(active)["error"]["message"].get<std::string>().find("cancel it first"), std::string::npos);
  ASSERT_EQ(c.Post((busy_path + "/cancel").c_str(), "", kJson)->status, 200);
  ASSERT_EQ(testing::WaitForJob(c, busy)["state"], "cancelled");
  EXPECT_EQ(c.Delete(busy_path.c_str())->status, 200);
}

TEST(Retention, ARankJobATrainJobBuildsOnStaysAndADeletedModelStopsActing) {
  TestServer s;
  auto c = s.Client();
  const std::string rank = testing::SubmitJob(c, {{"kind", "rank"},
                                                  {"rewards", {{{"name", "a"}, {"source", "1 - abs(d)"}},
                                                               {{"name", "b"}, {"source", "-abs(d)"}}}},
                                                  {"env", {{"max_steps", 30}}},
                                                  {"tracks", {{"count", 1}}},
                                                  {"mcts", {{"iterations", 5}}}})["id"];
  ASSERT_EQ(testing::WaitForJob(c, rank)["state"], "succeeded");
  const std::string train = testing::SubmitJob(c, {{"kind", "train"},
                                                   {"from_job", rank},
                                                   {"dqn", {{"steps", 300}, {"learning_starts", 100}}},
                                                   {"env", {{"max_steps", 30}}},
                                                   {"tracks", {{"count", 1}}}})["id"];
  const auto trained = testing::WaitForJob(c, train);
  ASSERT_EQ(trained["state"], "succeeded") << trained.dump();
  auto used = c.Delete(("/v1/jobs/" + rank).c_str());
  ASSERT_TRUE(used);
  EXPECT_EQ(used->status, 409);
  EXPECT_EQ(Json(used)["error"]["code"], "job_in_use");
  EXPECT_NE(Json(used)["error"]["message"].get<std::string>().find(train), std::string::npos) << used->body;

  const std::string act = trained["result"]["model"]["act"];
  const std::string obs = json{{"obs", std::vector<double>(10, 0.05)}}.dump();
  ASSERT_EQ(c.Post(act.c_str(), obs, kJson)->status, 200);  // loaded and cached
  EXPECT_EQ(c.Delete(("/v1/jobs/" + train).c_str())->status, 200);
  EXPECT_EQ(c.Post(act.c_str(), obs, kJson)->status, 404);
  EXPECT_EQ(c.Delete(("/v1/jobs/" + rank).c_str())->status, 200);
}

TEST(Retention, MetricsShowTheStoreShrinkAfterGc) {
  testing::TempDir dir;
  const std::string db = dir.File("gc.db");
  TestServer s({}, db);
  auto c = s.Client();
  EXPECT_EQ(Scrape(c, "ra_gc_last_run_timestamp_seconds"), 0);
  std::vector<std::string> ids;
  for (int seed = 1; seed <= 4; ++seed) {
    ids.push_back(testing::SubmitJob(c, {{"kind", "rank"},
                                         {"rewards", {{{"name", "a"}, {"source", "1 - abs(d)"}},
                                                      {{"name", "b"}, {"source", "-abs(d)"}}}},
                                         {"env", {{"max_steps", 60}}},
                                         {"tracks", {{"count", 2}, {"seed", seed}}},
                                         {"mcts", {{"iterations", 5}}}})["id"]);
  }
  for (const auto& id : ids) ASSERT_EQ(testing::WaitForJob(c, id)["state"], "succeeded");
  auto pin = c.Post(("/v1/jobs/" + ids[0] + "/pin").c_str(), "", kJson);
  ASSERT_EQ(pin->status, 200);
  const double full = Scrape(c, "ra_store_size_bytes");
  EXPECT_GT(full, 0);

  Cli bad = RunRewardaudit("gc --db " + db);
  EXPECT_EQ(bad.exit_code, 2) << bad.out;  // no limit given: nothing to do, said so

  // Every finished job is older than a millisecond by now (the server answered since).
  const std::string age = " --max-age-days 0.00000001 --json";
  Cli dry = RunRewardaudit("gc --db " + db + age + " --dry-run");
  ASSERT_EQ(dry.exit_code, 0) << dry.out;
  const auto planned = json::parse(dry.out, nullptr, false);
  ASSERT_EQ(planned["deleted"].size(), 3u) << dry.out;  // not the pinned one
  EXPECT_EQ(planned["deleted"][0]["id"], ids[1]);
  EXPECT_EQ(c.Get(("/v1/jobs/" + ids[1]).c_str())->status, 200);  // a dry run deletes nothing
  EXPECT_EQ(Scrape(c, "ra_gc_jobs_deleted_total"), 0);

  Cli run = RunRewardaudit("gc --db " + db + age);
  ASSERT_EQ(run.exit_code, 0) << run.out;
  EXPECT_EQ(json::parse(run.out, nullptr, false)["deleted"].size(), 3u) << run.out;
  const double after = Scrape(c, "ra_store_size_bytes");
  EXPECT_LT(after, full) << "the store did not shrink: " << full << " -> " << after;
  EXPECT_EQ(Scrape(c, "ra_gc_jobs_deleted_total"), 3);
  EXPECT_GT(Scrape(c, "ra_gc_last_run_timestamp_seconds"), 0);
  auto metrics = c.Get("/metrics");
  EXPECT_NE(metrics->body.find("ra_store_rows{table=\"jobs\"} 1\n"), std::string::npos) << metrics->body;
  for (std::size_t i = 1; i < ids.size(); ++i) EXPECT_EQ(c.Get(("/v1/jobs/" + ids[i]).c_str())->status, 404);
  EXPECT_EQ(c.Get(("/v1/jobs/" + ids[0]).c_str())->status, 200);
  const auto health = Json(c.Get("/healthz"));
  EXPECT_EQ(health["store"]["size_bytes"].get<double>(), after);
  EXPECT_TRUE(health["store"]["last_gc"].is_string()) << health.dump();
}

TEST(Retention, TheServerRunsItsOwnPassesAndStopsThemAtShutdown) {
  testing::TempDir dir;
  ServiceConfig config;
  config.db_path = dir.File("loop.db");
  config.http.host = "127.0.0.1";
  config.http.port = 0;
  config.job_threads = 1;
  config.extra_kinds.push_back(std::make_shared<testing::TestKind>());
  config.retention.policy.max_age_days = 1e-8;  // ~1 ms: any finished job
  config.retention.interval_s = 0.05;
  auto svc = Service::Create(std::move(config));
  ASSERT_TRUE(svc) << svc.error().message;
  auto port = (*svc)->Start();
  ASSERT_TRUE(port);
  httplib::Client c("127.0.0.1", *port);
  const std::string id = testing::SubmitJob(c, {{"kind", "test"}, {"duration_ms", 1}})["id"];
  ASSERT_TRUE(testing::WaitUntil([&] { return c.Get(("/v1/jobs/" + id).c_str())->status == 404; },
                                 std::chrono::seconds(20)));
  // The pass records itself after its deletes, and counts itself after that.
  EXPECT_TRUE(testing::WaitUntil(
      [&] { return Scrape(c, "ra_gc_jobs_deleted_total") >= 1 && (*svc)->retention().passes() >= 1; },
      std::chrono::seconds(20)));
  (*svc)->Shutdown();  // joins the GC thread; it would hang here if the wait were not woken
}

}  // namespace
}  // namespace ra::service
