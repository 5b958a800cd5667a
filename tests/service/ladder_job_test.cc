// A rank job with a ladder over HTTP: the result carries the ladder, ladder.svg draws it,
// a rank job without one answers 404 no_ladder, and a bad ladder is refused naming its field.
#include <gtest/gtest.h>

#include <set>

#include "tests/service/test_server.h"

namespace ra::service {
namespace {

using nlohmann::json;
using testing::Json;

// Tiny on purpose: 2 candidates × 2 levels × 2 tracks × 30 steps at 10 iterations.
json LadderJob(json ladder) {
  return {{"kind", "rank"},
          {"rewards", {{{"name", "survive"}, {"source", "off_track ? 0 : 1"}},
                       {{"name", "leave"}, {"source", "off_track ? 100 : 0"}}}},
          {"tracks", {{"seed", 0}, {"count", 2}}},
          {"mcts", {{"iterations", 10}}},
          {"env", {{"max_steps", 30}}},
          {"references", false},
          {"ladder", std::move(ladder)}};
}

TEST(LadderJob, ResultAndPlotOverHttp) {
  testing::TestServer s({.workers = 1});
  auto c = s.Client();
  const json queued = testing::SubmitJob(c, LadderJob({{"axis", "speed"}, {"levels", {10, 40}}}));
  const json job = testing::WaitForJob(c, queued.value("id", ""));
  ASSERT_EQ(job.value("state", ""), "succeeded") << job.dump();
  const json& ladder = job["result"]["ladder"];
  EXPECT_EQ(ladder["axis"], "speed");
  EXPECT_EQ(ladder["levels"], json({10.0, 40.0}));
  EXPECT_EQ(job["config"]["ladder"]["levels"], json({10.0, 40.0}));
  ASSERT_EQ(ladder["candidates"].size(), 2u);
  std::set<std::string> names;
  for (const auto& cand : ladder["candidates"]) {
    names.insert(cand["name"].get<std::string>());
    ASSERT_EQ(cand["levels"].size(), 2u);
    EXPECT_EQ(cand["levels"][0]["level"], 10.0);
    EXPECT_LE(cand["levels"][0]["mean_steps"].get<double>(), 30.0);
  }
  EXPECT_EQ(names, (std::set<std::string>{"survive", "leave"}));
  EXPECT_EQ(ladder["order"].size(), 2u);

  auto svg = c.Get(("/v1/jobs/" + job["id"].get<std::string>() + "/plots/ladder.svg").c_str());
  ASSERT_TRUE(svg);
  EXPECT_EQ(svg->status, 200) << svg->body;
  EXPECT_EQ(svg->get_header_value("Content-Type"), "image/svg+xml; charset=utf-8");
  EXPECT_NE(svg->body.find("<svg xmlns=\"http://www.w3.org/2000/svg\""), std::string::npos) << svg->body.substr(0, 80);
  for (const auto& n : names) EXPECT_NE(svg->body.find("data-series=\"" + n + "\""), std::string::npos) << n;
  EXPECT_NE(svg->body.find("speed (m/s)"), std::string::npos);
}

TEST(LadderJob, NoLadderPlotWithoutALadderAndBadLaddersAreRefused) {
  testing::TestServer s({.workers = 1});
  auto c = s.Client();
  json plain = LadderJob(nullptr);
  plain.erase("ladder");
  plain["rewards"].erase(1);
  plain["tracks"]["count"] = 1;
  const json job = testing::WaitForJob(c, testing::SubmitJob(c, plain).value("id", ""));
  ASSERT_EQ(job.value("state", ""), "succeeded") << job.dump();
  EXPECT_FALSE(job["result"].contains("ladder"));
  const std::string base = "/v1/jobs/" + job["id"].get<std::string>() + "/plots/";
  auto none = c.Get((base + "ladder.svg").c_str());
  ASSERT_TRUE(none);
  EXPECT_EQ(none->status, 404);
  EXPECT_EQ(Json(none)["error"]["code"], "no_ladder");
  auto other = c.Get((base + "nope.svg").c_str());
  ASSERT_TRUE(other);
  EXPECT_NE(Json(other)["error"]["message"].get<std::string>().find("ladder"), std::string::npos);

  for (const json& bad : {json{{"axis", "speed"}, {"levels", {10}}}, json{{"axis", "speed"}, {"levels", {30, 10}}},
                          json{{"axis", "mass"}, {"levels", {1, 2}}}}) {
    auto r = c.Post("/v1/jobs", LadderJob(bad).dump(), "application/json");
    ASSERT_TRUE(r);
    EXPECT_EQ(r->status, 422) << bad.dump() << " " << r->body;
    EXPECT_TRUE(Json(r)["error"]["field"].get<std::string>().starts_with("ladder")) << r->body;
  }
}

}  // namespace
}  // namespace ra::service
