// Job webhooks against a real receiver on loopback: a gate job's notification with a
// signature the receiver verifies independently (OpenSSL HMAC), a retry after one 500
// recorded per job, and refusal (422) of destinations outside the allowlist.
#include <openssl/evp.h>
#include <openssl/hmac.h>

#include <cstring>
#include <mutex>

#include <gtest/gtest.h>

#include "service/webhooks/webhook_url.h"
#include "tests/service/test_server.h"

namespace ra::service {
namespace {

using nlohmann::json;
using testing::Json;
using testing::TestServer;

constexpr const char* kSecret = "test-webhook-secret";
constexpr const char* kJson = "application/json";

std::string Hmac(const std::string& body) {
  unsigned char mac[EVP_MAX_MD_SIZE];
  unsigned int len = 0;
  HMAC(EVP_sha256(), kSecret, static_cast<int>(std::strlen(kSecret)),
       reinterpret_cast<const unsigned char*>(body.data()), body.size(), mac, &len);
  char hex[3];
  std::string out = "sha256=";
  for (unsigned int i = 0; i < len; ++i) {
    std::snprintf(hex, sizeof hex, "%02x", mac[i]);
    out += hex;
  }
  return out;
}

// A webhook receiver on 127.0.0.1: answers 500 to the first `failures` POSTs, then 200.
class Receiver {
 public:
  explicit Receiver(int failures) : failures_(failures) {
    server_.Post("/hook", [this](const httplib::Request& req, httplib::Response& res) {
      std::lock_guard lock(mu_);
      received_.push_back({req.body, req.get_header_value("X-Rewardaudit-Signature"),
                           req.get_header_value("X-Rewardaudit-Attempt")});
      res.status = static_cast<int>(received_.size()) <= failures_ ? 500 : 200;
      res.set_content("{}", "application/json");
    });
    port_ = server_.bind_to_any_port("127.0.0.1");
    thread_ = std::thread([this] { server_.listen_after_bind(); });
    testing::WaitUntil([this] { return server_.is_running(); }, std::chrono::seconds(5));
  }
  ~Receiver() {
    server_.stop();
    thread_.join();
  }
  struct Call {
    std::string body, signature, attempt;
  };
  std::vector<Call> calls() {
    std::lock_guard lock(mu_);
    return received_;
  }
  std::string url() const { return "http://127.0.0.1:" + std::to_string(port_) + "/hook"; }

 private:
  int failures_;
  httplib::Server server_;
  std::thread thread_;
  int port_ = 0;
  std::mutex mu_;
  std::vector<Call> received_;
};

testing::TestServerOptions WithWebhooks() {
  testing::TestServerOptions o;
  o.webhooks.allow = {"127.0.0.1"};
  o.webhooks.secret = kSecret;
  o.webhooks.backoff_s = 0.05;
  o.webhooks.timeout_s = 2;
  o.webhooks.max_attempts = 3;
  return o;
}

json Hooks(httplib::Client& c, const std::string& job) {
  return Json(c.Get(("/v1/jobs/" + job + "/webhooks").c_str()));
}

bool Settled(httplib::Client& c, const std::string& job) {
  const json h = Hooks(c, job);
  return h.contains("webhooks") && !h["webhooks"].empty() && h["webhooks"][0]["state"] != "pending";
}

TEST(Webhooks, AGateJobNotifiesWithAVerifiableSignature) {
  Receiver receiver(0);
  TestServer s(WithWebhooks());
  auto c = s.Client();
  const json job = testing::SubmitJob(
      c, {{"kind", "gate"},
          {"candidate", {{"name", "keep"}, {"source", "off_track ? -10 : 1 - abs(d)"}}},
          {"baseline", {{"name", "keep"}, {"source", "off_track ? -10 : 1 - abs(d)"}}},
          {"tracks", {{"count", 2}}},
          {"mcts", {{"iterations", 10}, {"depth", 10}}},
          {"env", {{"max_steps", 40}}},
          {"notify", {{"url", receiver.url()}}}});
  const std::string id = job["id"];
  testing::WaitForJob(c, id);
  ASSERT_TRUE(testing::WaitUntil([&] { return Settled(c, id); }, std::chrono::seconds(30)));
  const auto calls = receiver.calls();
  ASSERT_EQ(calls.size(), 1u);
  EXPECT_EQ(calls[0].signature, Hmac(calls[0].body));
  const json body = json::parse(calls[0].body);
  EXPECT_EQ(body["event"], "job.finished");
  EXPECT_EQ(body["job"]["id"], id);
  EXPECT_EQ(body["job"]["state"], "succeeded");
  EXPECT_EQ(body["verdict"], "pass");
  const json hooks = Hooks(c, id);
  EXPECT_EQ(hooks["webhooks"][0]["state"], "delivered");
  EXPECT_EQ(hooks["webhooks"][0]["attempts"], 1);
  EXPECT_EQ(hooks["webhooks"][0]["last_status"], 200);
  EXPECT_FALSE(job["config"].contains("notify"));  // delivery is not part of the config (or the cache key)
}

TEST(Webhooks, AFailedPostIsRetriedWithBackoffAndRecorded) {
  Receiver receiver(1);
  TestServer s(WithWebhooks());
  auto c = s.Client();
  const json job = testing::SubmitJob(c, {{"kind", "test"}, {"duration_ms", 10}, {"notify", {{"url", receiver.url()}}}});
  const std::string id = job["id"];
  ASSERT_TRUE(testing::WaitUntil([&] { return Settled(c, id); }, std::chrono::seconds(30)));
  const auto calls = receiver.calls();
  ASSERT_EQ(calls.size(), 2u);
  EXPECT_EQ(calls[0].attempt, "1");
  EXPECT_EQ(calls[1].attempt, "2");
  EXPECT_EQ(calls[0].body, calls[1].body);  // the same signed summary each time
  EXPECT_EQ(calls[1].signature, Hmac(calls[1].body));
  const json hook = Hooks(c, id)["webhooks"][0];
  EXPECT_EQ(hook["state"], "delivered");
  EXPECT_EQ(hook["attempts"], 2);
  EXPECT_EQ(hook["last_status"], 200);
}

TEST(Webhooks, GivingUpAfterMaxAttemptsIsRecordedAsFailed) {
  Receiver receiver(100);
  TestServer s(WithWebhooks());
  auto c = s.Client();
  const json job = testing::SubmitJob(c, {{"kind", "test"}, {"duration_ms", 10}, {"notify", {{"url", receiver.url()}}}});
  ASSERT_TRUE(testing::WaitUntil([&] { return Settled(c, job["id"]); }, std::chrono::seconds(30)));
  const json hook = Hooks(c, job["id"])["webhooks"][0];
  EXPECT_EQ(hook["state"], "failed");
  EXPECT_EQ(hook["attempts"], 3);
  EXPECT_EQ(hook["last_status"], 500);
  EXPECT_EQ(receiver.calls().size(), 3u);
}

TEST(Webhooks, DestinationsOutsideTheAllowlistAreRefusedAtSubmission) {
  Receiver receiver(0);
  TestServer s(WithWebhooks());
  auto c = s.Client();
  auto refuse = [&c](const json& notify) {
    auto r = c.Post("/v1/jobs", json{{"kind", "test"}, {"notify", notify}}.dump(), kJson);
    EXPECT_TRUE(r);
    if (!r) return std::string();
    EXPECT_EQ(r->status, 422) << r->body;
    return Json(r)["error"].value("field", "");
  };
  EXPECT_EQ(refuse({{"url", "http://localhost:9/hook"}}), "notify.url");  // a name, not the allowed address
  EXPECT_EQ(refuse({{"url", "http://10.0.0.1/hook"}}), "notify.url");
  EXPECT_EQ(refuse({{"url", "ftp://127.0.0.1/hook"}}), "notify.url");
  EXPECT_EQ(refuse({{"url", "http://user@127.0.0.1/hook"}}), "notify.url");
  EXPECT_EQ(refuse({{"url", receiver.url()}, {"secret", "x"}}), "notify.secret");
  EXPECT_EQ(refuse("http://127.0.0.1/"), "notify");
  // Nothing was queued, and nothing reached the receiver.
  EXPECT_TRUE(Json(c.Get("/v1/jobs"))["jobs"].empty());
  EXPECT_TRUE(receiver.calls().empty());
}

TEST(Webhooks, AServerWithoutAnAllowlistRefusesEveryNotify) {
  TestServer s;
  auto c = s.Client();
  auto r = c.Post("/v1/jobs", json{{"kind", "test"}, {"notify", {{"url", "http://127.0.0.1:9/x"}}}}.dump(), kJson);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 422);
  EXPECT_NE(Json(r)["error"]["message"].get<std::string>().find("--webhook-allow"), std::string::npos);
}

TEST(WebhookUrls, AllowlistEntriesMatchHostOrHostAndPort) {
  auto u = ParseWebhookUrl("https://CI.Example.com:8443/hooks/ra?x=1");
  ASSERT_TRUE(u.has_value());
  EXPECT_EQ(u->host, "ci.example.com");
  EXPECT_EQ(u->port, 8443);
  EXPECT_EQ(u->path, "/hooks/ra?x=1");
  EXPECT_EQ(u->origin(), "https://ci.example.com:8443");
  EXPECT_TRUE(Allowed(*u, {"ci.example.com"}));
  EXPECT_TRUE(Allowed(*u, {"ci.example.com:8443"}));
  EXPECT_FALSE(Allowed(*u, {"ci.example.com:443"}));
  EXPECT_FALSE(Allowed(*u, {"example.com"}));
  auto v6 = ParseWebhookUrl("http://[::1]:9000");
  ASSERT_TRUE(v6.has_value());
  EXPECT_EQ(v6->host, "::1");
  EXPECT_EQ(v6->path, "/");
  EXPECT_TRUE(Allowed(*v6, {"[::1]:9000"}));
  EXPECT_FALSE(ParseWebhookUrl("http://127.0.0.1:99999/").has_value());
  EXPECT_FALSE(ParseWebhookUrl("http://127.0.0.1/#frag").has_value());
}

}  // namespace
}  // namespace ra::service
