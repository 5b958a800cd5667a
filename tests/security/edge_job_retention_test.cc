// Rows JR1–JR8: the retention routes DELETE /v1/jobs/{id}, POST and DELETE
// /v1/jobs/{id}/pin (docs/operations.md, "Retention") under hostile input — no or wrong
// token, bad and huge ids, bodies where none is expected, other methods, rebinding names,
// odd path shapes. Each answer is the safe one (docs/service.md, "Security and limits"),
// and every refused request leaves the job as it was: still stored, pin unchanged.
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tests/service/raw_http.h"
#include "tests/service/test_server.h"

namespace ra::service {
namespace {

using nlohmann::json;
using testing::Json;

const std::string kToken = "write-secret";
const httplib::Headers kAuth = {{"Authorization", "Bearer " + kToken}};

// A finished `test` job (a new tag each: an equal config would be answered from the cache); its id.
std::string FinishedJob(httplib::Client& c, const httplib::Headers& auth) {
  static int tag = 0;
  auto r = c.Post("/v1/jobs", auth, json{{"kind", "test"}, {"duration_ms", 1}, {"tag", ++tag}}.dump(),
                  "application/json");
  EXPECT_TRUE(r);
  EXPECT_EQ(r->status, 202) << r->body;
  const std::string id = Json(r).value("id", "");
  for (int i = 0; i < 30; ++i) {
    if (Json(c.Get("/v1/jobs/" + id + "?wait=10", auth)).value("state", "") == "succeeded") return id;
  }
  ADD_FAILURE() << "job " << id << " did not finish";
  return id;
}

// The job is still stored with this pin.
void ExpectUntouched(httplib::Client& c, const std::string& id, bool pinned, const httplib::Headers& auth = kAuth) {
  auto r = c.Get("/v1/jobs/" + id, auth);
  ASSERT_TRUE(r);
  ASSERT_EQ(r->status, 200) << "job " << id << " is gone: " << r->body;
  EXPECT_EQ(Json(r).value("pinned", !pinned), pinned) << r->body;
}

std::string Code(const httplib::Result& r) { return r ? Json(r)["error"].value("code", "") : "no answer"; }

struct Call {
  std::string method;  // DELETE or POST
  std::string suffix;  // "" or "/pin"
};
const std::vector<Call> kRoutes = {{"DELETE", ""}, {"POST", "/pin"}, {"DELETE", "/pin"}};

httplib::Result Send(httplib::Client& c, const Call& call, const std::string& id, const httplib::Headers& h) {
  const std::string path = "/v1/jobs/" + id + call.suffix;
  return call.method == "POST" ? c.Post(path, h, "", "application/json") : c.Delete(path, h);
}

TEST(EdgeJobRetention, JR1_NoOrWrongTokenIs401BeforeTheIdIsLookedUp) {
  testing::TestServer s({.token = kToken});
  auto c = s.Client();
  const std::string id = FinishedJob(c, kAuth);
  const std::vector<httplib::Headers> bad = {
      {}, {{"Authorization", "Bearer wrong"}}, {{"Authorization", "Bearer " + kToken + "x"}},
      {{"Authorization", "Bearer"}}, {{"Authorization", "Basic " + kToken}}, {{"Authorization", kToken}}};
  for (const Call& call : kRoutes) {
    for (const auto& h : bad) {
      // A missing job answers as an existing one: no existence oracle without the token.
      for (const std::string& target : {id, std::string("job_missing")}) {
        auto r = Send(c, call, target, h);
        ASSERT_TRUE(r) << call.method << call.suffix;
        EXPECT_EQ(r->status, 401) << call.method << " " << target << call.suffix << ": " << r->body;
        EXPECT_EQ(Code(r), "unauthorized");
        EXPECT_EQ(r->get_header_value("WWW-Authenticate"), "Bearer realm=\"rewardaudit\"");
      }
    }
  }
  ExpectUntouched(c, id, false);
}

TEST(EdgeJobRetention, JR2_BadIdsAre404AndTouchNoOtherJob) {
  testing::TestServer s({.token = kToken});
  auto c = s.Client();
  const std::string id = FinishedJob(c, kAuth);
  ASSERT_EQ(c.Post("/v1/jobs/" + id + "/pin", kAuth, "", "application/json")->status, 200);
  const std::string keep = FinishedJob(c, kAuth);
  // SQL-shaped, NUL, non-ASCII, a prefix and an extension of a real id, wildcards.
  const std::vector<std::string> ids = {"job_missing", "job_x'%20OR%20'1'='1", "%27%3B%20DELETE%20FROM%20jobs%3B--",
                                        "%00", id + "%00", "j%C3%B6b", id.substr(0, id.size() - 1), id + "0",
                                        "%25", "*", "job_%25", "%2e%2e"};
  for (const Call& call : kRoutes) {
    for (const std::string& bad : ids) {
      auto r = Send(c, call, bad, kAuth);
      ASSERT_TRUE(r) << bad;
      EXPECT_EQ(r->status, 404) << call.method << " " << bad << call.suffix << ": " << r->body;
      EXPECT_EQ(Code(r), "not_found") << bad;
    }
  }
  ExpectUntouched(c, id, true);
  ExpectUntouched(c, keep, false);
  EXPECT_EQ(Json(c.Get("/v1/jobs", kAuth))["jobs"].size(), 2u);
}

TEST(EdgeJobRetention, JR3_HugeIdsAreAnsweredBoundedAndTheServerStaysUp) {
  testing::TestServer s({.token = kToken});
  auto c = s.Client();
  const std::string id = FinishedJob(c, kAuth);
  for (const Call& call : kRoutes) {
    // Under the head limit: an unknown id; over it: refused before routing.
    auto long_id = Send(c, call, std::string(5000, '9'), kAuth);
    ASSERT_TRUE(long_id);
    EXPECT_EQ(long_id->status, 404) << call.method << call.suffix;
    auto huge = Send(c, call, std::string(100000, '9'), kAuth);
    ASSERT_TRUE(huge);
    EXPECT_EQ(huge->status, 431) << call.method << call.suffix;
    EXPECT_EQ(Code(huge), "headers_too_large");
  }
  auto health = c.Get("/healthz");
  ASSERT_TRUE(health);
  EXPECT_EQ(health->status, 200);
  ExpectUntouched(c, id, false);
}

TEST(EdgeJobRetention, JR4_ABodyNeverChangesWhatTheRouteDoes) {
  testing::TestServer s({.token = kToken, .max_body = 4096});
  auto c = s.Client();
  const std::string id = FinishedJob(c, kAuth);
  const std::string path = "/v1/jobs/" + id;
  // A JSON body asking for the opposite is ignored: the method decides.
  auto pin = c.Post(path + "/pin", kAuth, R"({"pinned":false})", "application/json");
  ASSERT_TRUE(pin);
  EXPECT_EQ(pin->status, 200) << pin->body;
  EXPECT_TRUE(Json(pin).value("pinned", false));
  // Nor does one claiming to force the delete of a pinned job.
  auto forced = c.Delete(path, kAuth, R"({"force":true})", "application/json");
  ASSERT_TRUE(forced);
  EXPECT_EQ(forced->status, 409) << forced->body;
  EXPECT_EQ(Code(forced), "job_pinned");
  // Malformed JSON where no body is read is not parsed either.
  auto junk = c.Delete(path + "/pin", kAuth, "[[[[{", "application/json");
  ASSERT_TRUE(junk);
  EXPECT_EQ(junk->status, 200) << junk->body;
  EXPECT_FALSE(Json(junk).value("pinned", true));
  ASSERT_EQ(c.Post(path + "/pin", kAuth, "", "application/json")->status, 200);
  // Form and multipart bodies are refused at the edge, before the handler (415).
  auto form = c.Delete(path + "/pin", kAuth, "pinned=false", "application/x-www-form-urlencoded");
  ASSERT_TRUE(form);
  EXPECT_EQ(form->status, 415);
  auto multipart = c.Delete(path + "/pin", kAuth, "--x\r\n\r\nx\r\n--x--", "multipart/form-data; boundary=x");
  ASSERT_TRUE(multipart);
  EXPECT_EQ(multipart->status, 415);
  ExpectUntouched(c, id, true);
  ASSERT_EQ(c.Delete(path + "/pin", kAuth)->status, 200);
  // A body over the limit is refused (413) before the job is deleted; announced and sent.
  auto big = c.Delete(path, kAuth, std::string(5000, ' '), "application/json");
  ASSERT_TRUE(big);
  EXPECT_EQ(big->status, 413);
  testing::RawConnection raw(s.port());
  ASSERT_TRUE(raw.Send("DELETE " + path + " HTTP/1.1\r\nHost: 127.0.0.1:" + std::to_string(s.port()) +
                       "\r\nAuthorization: Bearer " + kToken + "\r\nContent-Length: 50000000\r\n\r\n"));
  EXPECT_EQ(testing::RawConnection::Status(raw.Receive()), 413);
  ExpectUntouched(c, id, false);
}

TEST(EdgeJobRetention, JR5_OtherMethodsAre405NamingTheAllowedOnes) {
  testing::TestServer s({.token = kToken});
  auto c = s.Client();
  const std::string id = FinishedJob(c, kAuth);
  const std::string job = "/v1/jobs/" + id;
  struct Case {
    std::string method, path, allow;
  };
  const std::vector<Case> cases = {
      {"GET", job + "/pin", "POST, DELETE"},   {"HEAD", job + "/pin", "POST, DELETE"},
      {"PUT", job + "/pin", "POST, DELETE"},   {"PATCH", job + "/pin", "POST, DELETE"},
      {"OPTIONS", job + "/pin", "POST, DELETE"}, {"PUT", job, "GET, DELETE"},
      {"PATCH", job, "GET, DELETE"},           {"POST", job, "GET, DELETE"}};
  for (const Case& k : cases) {
    testing::RawConnection raw(s.port());
    ASSERT_TRUE(raw.Send(k.method + " " + k.path + " HTTP/1.1\r\nHost: 127.0.0.1:" + std::to_string(s.port()) +
                         "\r\nAuthorization: Bearer " + kToken + "\r\nContent-Length: 0\r\nConnection: close\r\n\r\n"));
    const std::string r = raw.Receive();
    EXPECT_EQ(testing::RawConnection::Status(r), 405) << k.method << " " << k.path << ": " << r.substr(0, 300);
    EXPECT_NE(r.find("Allow: " + k.allow + "\r\n"), std::string::npos) << k.method << " " << k.path << ": " << r;
  }
  ExpectUntouched(c, id, false);
}

TEST(EdgeJobRetention, JR6_RebindingNamesCannotDeleteOrPinWithoutAToken) {
  testing::TestServer s;  // auth off: loopback names alone may write
  auto c = s.Client();
  const std::string id = FinishedJob(c, {});
  for (const std::string name : {"127.evil.example", "127.0.0.1.evil.example", "evil.example"}) {
    const std::string host = name + ":" + std::to_string(s.port());
    const httplib::Headers rebound = {{"Host", host}, {"Origin", "http://" + host}};
    const httplib::Headers origin_only = {{"Origin", "http://" + host}};
    for (const Call& call : kRoutes) {
      for (const auto& h : {rebound, origin_only}) {
        auto r = Send(c, call, id, h);
        ASSERT_TRUE(r);
        EXPECT_EQ(r->status, 403) << call.method << call.suffix << " as " << name << ": " << r->body;
        EXPECT_EQ(Code(r), "forbidden");
      }
    }
  }
  ExpectUntouched(c, id, false, {});
}

TEST(EdgeJobRetention, JR7_OddPathShapesMatchNoRoute) {
  testing::TestServer s({.token = kToken});
  auto c = s.Client();
  const std::string id = FinishedJob(c, kAuth);
  // (An encoded slash, `{id}%2Fpin`, is decoded before routing: it is the pin route itself.)
  const std::vector<std::string> paths = {"/v1/jobs/" + id + "/",     "/v1/jobs//pin",
                                          "/v1/jobs/" + id + "/pin/", "/v1/jobs/" + id + "/pin/x",
                                          "/v1/jobs/" + id + "/PIN",  "/v1/jobs/..%2F" + id,
                                          "/v1//jobs/" + id,          "/V1/jobs/" + id};
  for (const std::string& p : paths) {
    for (const std::string method : {"POST", "DELETE"}) {
      auto r = method == "POST" ? c.Post(p, kAuth, "", "application/json") : c.Delete(p, kAuth);
      ASSERT_TRUE(r) << p;
      EXPECT_EQ(r->status, 404) << method << " " << p << ": " << r->body;
    }
  }
  ExpectUntouched(c, id, false);
}

TEST(EdgeJobRetention, JR8_ActiveJobsAre409AndADeletedJobIsGoneForEveryRoute) {
  testing::TestServer s({.token = kToken});
  auto c = s.Client();
  auto busy = c.Post("/v1/jobs", kAuth, json{{"kind", "test"}, {"duration_ms", 60000}}.dump(), "application/json");
  ASSERT_TRUE(busy);
  const std::string running = Json(busy).value("id", "");
  auto active = c.Delete("/v1/jobs/" + running, kAuth);
  ASSERT_TRUE(active);
  EXPECT_EQ(active->status, 409) << active->body;
  EXPECT_EQ(Code(active), "job_active");
  ExpectUntouched(c, running, false);
  ASSERT_EQ(c.Post("/v1/jobs/" + running + "/cancel", kAuth, "", "application/json")->status, 200);

  const std::string id = FinishedJob(c, kAuth);
  ASSERT_EQ(c.Delete("/v1/jobs/" + id, kAuth)->status, 200);
  for (const Call& call : kRoutes) {
    auto r = Send(c, call, id, kAuth);
    ASSERT_TRUE(r);
    EXPECT_EQ(r->status, 404) << call.method << call.suffix << ": " << r->body;
  }
  EXPECT_EQ(c.Get("/v1/jobs/" + id, kAuth)->status, 404);
}

}  // namespace
}  // namespace ra::service
