// `gate` jobs over HTTP: verdicts both ways round, the verdict route (200 / 202 / 409),
// the JUnit artifact, the cache answering an unchanged pair, and field errors.
#include <gtest/gtest.h>

#include "tests/service/test_server.h"

namespace ra::service {
namespace {

using nlohmann::json;
using testing::Json;
using testing::TestServer;

constexpr const char* kJson = "application/json";

const json kCentering = {{"name", "centering"}, {"source", "off_track ? -10 : 1 - abs(d)"}};
const json kSurvival = {{"name", "survival"}, {"source", "off_track ? 0 : 1"}};

json GateBody(const json& candidate, const json& baseline, const json& rules = json::object()) {
  json body = {{"kind", "gate"},
               {"candidate", candidate},
               {"baseline", baseline},
               {"tracks", {{"seed", 0}, {"count", 6}}},
               {"mcts", {{"iterations", 30}, {"depth", 15}}},
               {"env", {{"max_steps", 120}}}};
  if (!rules.empty()) body["rules"] = rules;
  return body;
}

json Verdict(httplib::Client& c, const std::string& id, int expect = 200) {
  auto r = c.Get(("/v1/jobs/" + id + "/verdict?wait=30").c_str());
  EXPECT_TRUE(r);
  if (!r) return nullptr;
  EXPECT_EQ(r->status, expect) << r->body;
  return Json(r);
}

TEST(GateJobs, CenteringPassesAgainstSurvivalAndTheReverseFailsWithItsReason) {
  TestServer s;
  auto c = s.Client();
  const json forward = testing::SubmitJob(c, GateBody(kCentering, kSurvival));
  const json reverse = testing::SubmitJob(c, GateBody(kSurvival, kCentering));
  const json pass = Verdict(c, forward["id"]);
  EXPECT_EQ(pass["verdict"], "pass") << pass.dump(2);
  EXPECT_EQ(pass["candidate"], "centering");
  EXPECT_TRUE(pass["reasons"].empty());
  const json fail = Verdict(c, reverse["id"]);
  EXPECT_EQ(fail["verdict"], "fail") << fail.dump(2);
  ASSERT_EQ(fail["reasons"].size(), 1u);
  EXPECT_EQ(fail["reasons"][0].get<std::string>().rfind("not_worse:", 0), 0u);
  EXPECT_EQ(fail["rules"][0]["rule"], "not_worse");
  EXPECT_FALSE(fail["rules"][0]["passed"].get<bool>());

  // The job's result carries the same verdict; junit.xml is an XML artifact with the failure.
  const json job = Json(c.Get(("/v1/jobs/" + reverse["id"].get<std::string>()).c_str()));
  EXPECT_EQ(job["result"]["verdict"], "fail");
  auto junit = c.Get(("/v1/jobs/" + reverse["id"].get<std::string>() + "/artifacts/junit.xml").c_str());
  ASSERT_TRUE(junit);
  EXPECT_EQ(junit->status, 200);
  EXPECT_EQ(junit->get_header_value("Content-Type"), "application/xml");
  EXPECT_NE(junit->body.find("<failure type=\"not_worse\""), std::string::npos) << junit->body;

  // Gating the unchanged pair again is answered from the store.
  const json again = testing::SubmitJob(c, GateBody(kSurvival, kCentering), 200);
  EXPECT_EQ(again["id"], reverse["id"]);
  EXPECT_EQ(again["cached"], true);
}

TEST(GateJobs, AStoredRewardGatedAgainstItselfPasses) {
  TestServer s;
  auto c = s.Client();
  auto created = c.Post("/v1/rewards", json{{"name", "keep"}, {"source", "1 - abs(d)"}}.dump(), kJson);
  ASSERT_TRUE(created);
  ASSERT_EQ(created->status, 201);
  const std::string id = Json(created)["id"];
  const json job = testing::SubmitJob(c, GateBody(id, id));
  const json v = Verdict(c, job["id"]);
  EXPECT_EQ(v["verdict"], "pass");
  EXPECT_NE(v["rules"][0]["message"].get<std::string>().find("not separated"), std::string::npos);
}

TEST(GateJobs, VerdictRouteAnswers202WhileQueuedAnd409ForOtherKinds) {
  TestServer s({.workers = 1});
  auto c = s.Client();
  const json blocker = testing::SubmitJob(c, {{"kind", "test"}, {"duration_ms", 60000}});
  const json gate = testing::SubmitJob(c, GateBody(kCentering, kSurvival));
  auto queued = c.Get(("/v1/jobs/" + gate["id"].get<std::string>() + "/verdict").c_str());
  ASSERT_TRUE(queued);
  EXPECT_EQ(queued->status, 202);
  EXPECT_TRUE(Json(queued)["verdict"].is_null());
  EXPECT_EQ(Json(queued)["state"], "queued");

  auto other = c.Get(("/v1/jobs/" + blocker["id"].get<std::string>() + "/verdict").c_str());
  ASSERT_TRUE(other);
  EXPECT_EQ(other->status, 409);
  EXPECT_EQ(Json(other)["error"]["code"], "wrong_kind");

  auto cancelled = c.Post(("/v1/jobs/" + gate["id"].get<std::string>() + "/cancel").c_str(), "", kJson);
  ASSERT_TRUE(cancelled);
  auto none = c.Get(("/v1/jobs/" + gate["id"].get<std::string>() + "/verdict").c_str());
  ASSERT_TRUE(none);
  EXPECT_EQ(none->status, 409);
  EXPECT_EQ(Json(none)["error"]["code"], "no_verdict");
  c.Post(("/v1/jobs/" + blocker["id"].get<std::string>() + "/cancel").c_str(), "", kJson);
  auto missing = c.Get("/v1/jobs/job_0000000000000000/verdict");
  ASSERT_TRUE(missing);
  EXPECT_EQ(missing->status, 404);
}

TEST(GateJobs, BadRulesAndMissingRolesAreFieldErrors) {
  TestServer s;
  auto c = s.Client();
  auto field_of = [&c](const json& body) {
    auto r = c.Post("/v1/jobs", body.dump(), kJson);
    EXPECT_TRUE(r);
    if (!r) return std::string();
    EXPECT_EQ(r->status, 422) << r->body;
    return Json(r)["error"].value("field", "");
  };
  EXPECT_EQ(field_of(GateBody(kCentering, kSurvival, {{"min_sucess_rate", 0.9}})), "rules.min_sucess_rate");
  EXPECT_EQ(field_of(GateBody(kCentering, kSurvival, {{"min_success_rate", 2}})), "rules.min_success_rate");
  EXPECT_EQ(field_of(GateBody(kCentering, kSurvival, {{"forbid_warnings", {"nope"}}})), "rules.forbid_warnings[0]");
  json no_baseline = GateBody(kCentering, kSurvival);
  no_baseline.erase("baseline");
  EXPECT_EQ(field_of(no_baseline), "baseline");
  json list = GateBody(kCentering, kSurvival);
  list["rewards"] = json::array({kCentering});
  EXPECT_EQ(field_of(list), "rewards");
  json adaptive = GateBody(kCentering, kSurvival);
  adaptive["adaptive"] = true;
  EXPECT_EQ(field_of(adaptive), "adaptive");
  // A DSL error in an inline role is a 400 naming it.
  auto dsl = c.Post("/v1/jobs", GateBody({{"name", "x"}, {"source", "1 +"}}, kSurvival).dump(), kJson);
  ASSERT_TRUE(dsl);
  EXPECT_EQ(dsl->status, 400);
  EXPECT_EQ(Json(dsl)["error"]["field"], "candidate.source");
}

}  // namespace
}  // namespace ra::service
