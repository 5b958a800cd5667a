// A bounded fuzz of the job and reward endpoints against the real binary on 127.0.0.1
// (issue 12): valid bodies mutated structurally (a value somewhere replaced by a hostile
// one: extreme numbers, wrong types, deep nesting, long strings) and byte-wise (flips,
// truncation), plus random bytes. Every answer must be a client error or success with a
// JSON body and a request id — never a 5xx, a hang or a dead server. Fixed seed, fixed
// count; accepted jobs are cancelled at once so the workers stay free.
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <httplib.h>
#include <nlohmann/json.hpp>

#include "tests/service/server_process.h"
#include "tests/service/test_util.h"

namespace ra::service {
namespace {

using nlohmann::json;

const std::vector<json>& Seeds() {
  static const std::vector<json> seeds = {
      {{"kind", "rank"},
       {"rewards", {{{"name", "a"}, {"source", "off_track ? -1 : 1"}}}},
       {"tracks", {{"seed", 1}, {"count", 1}}},
       {"mcts", {{"iterations", 5}, {"depth", 5}}},
       {"env", {{"max_steps", 20}, {"speed", 10}, {"sample_spacing", 0.5}, {"lookahead", 5}}}},
      {{"kind", "train"},
       {"rewards", {{{"name", "b"}, {"source", "1 - abs(d)"}, {"params", json::object()}}}},
       {"dqn", {{"steps", 200}, {"hidden", {8, 8}}, {"batch_size", 8}, {"learning_starts", 50}}},
       {"tracks", {{"count", 1}}},
       {"env", {{"max_steps", 20}}}},
      {{"kind", "mpc"}, {"tracks", {{"count", 1}}}, {"env", {{"max_steps", 20}}}, {"mpc", {{"objective", "tracking"}}}},
      {{"kind", "tune"},
       {"rewards", {{{"name", "c"}, {"source", "param k = 1 in [0, 2];\nk * (1 - abs(d))"}}}},
       {"tune", {{"budget", 2}}},
       {"tracks", {{"count", 1}}},
       {"mcts", {{"iterations", 5}}},
       {"env", {{"max_steps", 20}}}},
      {{"source", "param p = 1 in [0, 5];\nlet x = abs(d);\noff_track ? -p : 1 - x"}, {"params", {{"p", 2}}}},
      {{"name", "fuzzed"}, {"source", "max(cos(psi) - abs(d), 0)"}},
  };
  return seeds;
}

json Hostile(std::mt19937_64& rng) {
  static const std::vector<json> values = {
      1e308, -1e308, 0, -1, 1e-320, 9223372036854775807LL, -9223372036854775807LL - 1, 4294967296LL, 0.5, 1e9,
      "", std::string(20000, 'x'), "1e400", "\u0000", "=HYPERLINK(\"x\")", true, nullptr, json::array(),
      json::object(), json::array({1, 2, 3}), json{{"k", json::array({json::object()})}}};
  return values[rng() % values.size()];
}

// Replaces one value at a random place in `j` (walking down at random).
void MutateValue(json& j, std::mt19937_64& rng, int depth = 0) {
  if ((j.is_object() || j.is_array()) && !j.empty() && depth < 6 && rng() % 4 != 0) {
    auto it = j.begin();
    std::advance(it, static_cast<long>(rng() % j.size()));
    MutateValue(*it, rng, depth + 1);
    return;
  }
  if (j.is_object() && rng() % 3 == 0) {
    j["extra" + std::to_string(rng() % 4)] = Hostile(rng);
    return;
  }
  j = Hostile(rng);
}

std::string MutateBytes(std::string s, std::mt19937_64& rng) {
  if (s.empty()) return s;
  switch (rng() % 4) {
    case 0:
      for (int i = 0; i < 3; ++i) s[rng() % s.size()] = static_cast<char>(rng() % 256);
      return s;
    case 1: return s.substr(0, rng() % s.size());
    case 2: return std::string(1 + rng() % 200, '[') + s;
    default: {
      std::string junk(1 + rng() % 64, ' ');
      for (char& c : junk) c = static_cast<char>(rng() % 256);
      return junk;
    }
  }
}

TEST(Fuzz, JobAndRewardEndpointsNeverAnswer5xxOrDie) {
  testing::TempDir dir;
  const int kRequests = testing::Sanitized() ? 150 : 400;
  testing::ServerProcess server(dir.File("fuzz.db"), dir.File("server.log"),
                                {"--workers", "1", "--max-queue", "100000", "--max-sim-steps", "1e6",
                                 "--max-train-work", "1e9", "--job-timeout", "20"});
  ASSERT_GT(server.port(), 0);
  httplib::Client c("127.0.0.1", server.port());
  c.set_read_timeout(30, 0);
  std::mt19937_64 rng(12);
  const char* routes[] = {"/v1/jobs", "/v1/validate", "/v1/rewards"};
  int accepted = 0, refused = 0;
  for (int i = 0; i < kRequests; ++i) {
    const std::size_t pick = rng() % Seeds().size();
    json body = Seeds()[pick];
    // Some requests keep their valid seed body, so the accepted paths (jobs queued and
    // cancelled, rewards stored) are exercised too, whatever the request count.
    const int rounds = static_cast<int>(rng() % 4);
    for (int k = 0; k < rounds; ++k) MutateValue(body, rng);
    std::string text = body.dump(-1, ' ', false, json::error_handler_t::replace);
    if (rng() % 4 == 0) text = MutateBytes(text, rng);
    const char* route = pick < 4 ? routes[0] : routes[1 + (rng() % 2)];
    const char* type = rng() % 5 == 0 ? "text/plain" : "application/json";
    auto r = c.Post(route, text, type);
    ASSERT_TRUE(r) << "no answer to request " << i << " on " << route << ": " << text.substr(0, 300);
    EXPECT_LT(r->status, 500) << route << " " << text.substr(0, 300) << " → " << r->body.substr(0, 300);
    if (r->status >= 400) {
      ++refused;
      const json e = json::parse(r->body, nullptr, false);
      EXPECT_TRUE(!e.is_discarded() && e["error"].contains("request_id")) << r->body.substr(0, 300);
    } else {
      ++accepted;
      const json j = json::parse(r->body, nullptr, false);
      if (r->status == 202) c.Post(("/v1/jobs/" + j.value("id", "") + "/cancel").c_str(), "", "application/json");
    }
  }
  auto h = c.Get("/healthz");
  ASSERT_TRUE(h);
  EXPECT_EQ(h->status, 200);
  EXPECT_GT(accepted, 0);
  EXPECT_GT(refused, 0);
}

}  // namespace
}  // namespace ra::service
