// 8 clients submitting and polling at once for ~10 s (3 s under sanitizers): the only
// error responses are the intended 429s and every accepted job reaches a final state.
#include <gtest/gtest.h>

#include <atomic>
#include <mutex>
#include <set>
#include <thread>

#include "tests/service/test_server.h"

namespace ra::service {
namespace {

using nlohmann::json;
using testing::Json;

TEST(Concurrency, EightClientsSubmitAndPollWithoutLosingJobs) {
  testing::TestServer s({.workers = 2, .max_queue = 12});
  const double seconds = testing::Sanitized() ? 3.0 : 10.0;
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  std::mutex mu;
  std::set<std::string> accepted;
  std::atomic<int> throttled{0}, polls{0}, unexpected{0}, tag{0};
  std::vector<std::thread> clients;
  for (int k = 0; k < 8; ++k) {
    clients.emplace_back([&, k] {
      auto c = s.Client();
      std::vector<std::string> mine;
      while (std::chrono::steady_clock::now() < end) {
        const json body = {{"kind", "test"}, {"duration_ms", 5 + k}, {"tag", tag.fetch_add(1)}};
        auto r = c.Post("/v1/jobs", body.dump(), "application/json");
        if (!r) {
          ++unexpected;
          continue;
        }
        if (r->status == 202) {
          const std::string id = Json(r)["id"];
          mine.push_back(id);
          std::lock_guard lock(mu);
          accepted.insert(id);
        } else if (r->status == 429) {
          ++throttled;
          std::this_thread::sleep_for(std::chrono::milliseconds(20));
        } else {
          ADD_FAILURE() << "unexpected " << r->status << ": " << r->body;
          ++unexpected;
        }
        if (!mine.empty()) {
          auto g = c.Get(("/v1/jobs/" + mine[mine.size() / 2]).c_str());
          if (!g || g->status != 200) ++unexpected;
          ++polls;
          auto l = c.Get("/v1/jobs?limit=5");
          if (!l || l->status != 200) ++unexpected;
        }
      }
    });
  }
  for (auto& t : clients) t.join();
  EXPECT_EQ(unexpected.load(), 0);
  EXPECT_GT(accepted.size(), 20u);
  EXPECT_GT(throttled.load(), 0) << "the queue limit was never reached";
  // Every accepted job is in the store and finishes.
  auto c = s.Client();
  for (const auto& id : accepted) {
    json j;
    for (int i = 0; i < 20; ++i) {
      j = Json(c.Get(("/v1/jobs/" + id + "?wait=10").c_str()));
      if (j.value("state", "") == "succeeded") break;
    }
    ASSERT_EQ(j.value("state", ""), "succeeded") << id;
  }
  std::int64_t total = 0;
  const auto counts = s.service().store().CountJobs();
  ASSERT_TRUE(counts);
  for (const auto& n : *counts) total += n.count;
  EXPECT_EQ(total, static_cast<std::int64_t>(accepted.size()));
  EXPECT_EQ(*s.service().store().IntegrityCheck(), "ok");
}

}  // namespace
}  // namespace ra::service
