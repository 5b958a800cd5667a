// A rank job's "learnability": true (docs/learnability.md, docs/service.md): over real HTTP,
// the result carries the same learnability axis as `rank --learnability` computes with
// learnability::AttachLearnability on the same config and seeds; the key is in the
// normalised config only when true; a non-boolean is a 422 naming the field; a ladder
// job carries the axis too.
#include <gtest/gtest.h>

#include <memory>
#include <vector>

#include "baselines/reference_policies.h"
#include "learnability/rank_axis.h"
#include "mcts/rank.h"
#include "reward/compiled_reward.h"
#include "tests/service/test_server.h"

namespace ra::service {
namespace {

using nlohmann::json;

constexpr const char* kSurvive = "off_track ? 0 : 1";
constexpr const char* kCenter = "off_track ? -1 : 1 - abs(d)";

// Tiny on purpose: 2 rewards, 2 tracks, K = 20, 100 steps.
json LearnJob() {
  return {{"kind", "rank"},
          {"rewards", {{{"name", "survive"}, {"source", kSurvive}}, {{"name", "center"}, {"source", kCenter}}}},
          {"tracks", {{"seed", 0}, {"count", 2}}},
          {"mcts", {{"iterations", 20}}},
          {"env", {{"max_steps", 100}}},
          {"analysis", false},
          {"learnability", true}};
}

// cpu_s is a measured time, the one field allowed to differ between two runs.
json WithoutCpu(json learnability) {
  learnability.erase("cpu_s");
  return learnability;
}

// What the CLI's path gives: mcts::Rank then AttachLearnability, on the job's own config.
json LocalReport(const json& job_config) {
  auto config = mcts::RankConfigFromJson(job_config);
  EXPECT_TRUE(config) << config.error().message;
  if (!config) return nullptr;
  config->threads = 1;  // the job's worker may use another count: the numbers must not move
  std::vector<mcts::Candidate> candidates;
  std::vector<learnability::LearnabilityCandidate> learn;
  for (const auto& [name, source] : {std::pair{"survive", kSurvive}, std::pair{"center", kCenter}}) {
    auto compiled = reward::Compile(source);
    EXPECT_TRUE(compiled);
    if (!compiled) return nullptr;
    auto reward = std::make_shared<const reward::CompiledReward>(std::move(*compiled));
    candidates.push_back({name, reward});
    learn.push_back({name, reward});
  }
  auto report = mcts::Rank(candidates, *config, {}, baselines::StandardReferences());
  EXPECT_TRUE(report) << report.error().message;
  if (!report) return nullptr;
  json j = mcts::ToJson(*report);
  const Status st = learnability::AttachLearnability(j, *report, learn, {});
  EXPECT_TRUE(st) << st.error().message;
  return j;
}

TEST(LearnabilityJob, RankJobMatchesTheCliAxis) {
  testing::TestServer s;
  auto c = s.Client();
  const json queued = testing::SubmitJob(c, LearnJob());
  const json job = testing::WaitForJob(c, queued.value("id", ""));
  ASSERT_EQ(job.value("state", ""), "succeeded") << job.dump();
  EXPECT_EQ(job["config"]["learnability"], true);
  const json& result = job["result"];
  ASSERT_EQ(result["ranking"].size(), 2u) << result.dump();
  ASSERT_TRUE(result.contains("predicted_learner_order")) << result.dump();

  const json local = LocalReport(result["config"]);
  ASSERT_TRUE(local.is_object());
  ASSERT_EQ(local["ranking"].size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    const json& row = result["ranking"][i];
    EXPECT_EQ(row["name"], local["ranking"][i]["name"]);
    ASSERT_TRUE(row.contains("learnability")) << row.dump();
    EXPECT_EQ(WithoutCpu(row["learnability"]), WithoutCpu(local["ranking"][i]["learnability"])) << row["name"];
    EXPECT_EQ(row["learnability"]["tracks"], 2);
  }
  EXPECT_EQ(result["predicted_learner_order"], local["predicted_learner_order"]);
  EXPECT_EQ(result["learner_order_rule"], local["learner_order_rule"]);
  EXPECT_EQ(result["learnability_config"], local["learnability_config"]);
}

TEST(LearnabilityJob, OffByDefaultAndABooleanOnly) {
  testing::TestServer s;
  auto c = s.Client();
  json plain = LearnJob();
  plain.erase("learnability");
  plain["env"]["max_steps"] = 30;
  const json job = testing::WaitForJob(c, testing::SubmitJob(c, plain).value("id", ""));
  ASSERT_EQ(job.value("state", ""), "succeeded") << job.dump();
  EXPECT_FALSE(job["config"].contains("learnability")) << "left out, the config is what it was before";
  EXPECT_FALSE(job["result"].contains("predicted_learner_order"));
  EXPECT_FALSE(job["result"]["ranking"][0].contains("learnability"));

  for (const json& bad : {json(1), json("true"), json(nullptr)}) {
    json body = LearnJob();
    body["learnability"] = bad;
    auto r = c.Post("/v1/jobs", body.dump(), "application/json");
    ASSERT_TRUE(r);
    EXPECT_EQ(r->status, 422) << r->body;  // invalid_config, as for "analysis"
    EXPECT_EQ(testing::Json(r)["error"].value("field", ""), "learnability") << r->body;
  }
}

TEST(LearnabilityJob, LadderJobCarriesTheAxis) {
  testing::TestServer s;
  auto c = s.Client();
  json body = LearnJob();
  body["env"]["max_steps"] = 30;
  body["mcts"]["iterations"] = 10;
  body["references"] = false;
  body["ladder"] = {{"axis", "speed"}, {"levels", {10, 40}}};
  const json job = testing::WaitForJob(c, testing::SubmitJob(c, body).value("id", ""));
  ASSERT_EQ(job.value("state", ""), "succeeded") << job.dump();
  const json& result = job["result"];
  ASSERT_TRUE(result.contains("ladder"));
  ASSERT_EQ(result["ranking"].size(), 2u);
  for (const auto& row : result["ranking"]) {
    ASSERT_TRUE(row.contains("learnability")) << row.dump();
    const double f1 = row["learnability"]["greedy_fraction"]["1"];
    EXPECT_GE(f1, 0.0);
    EXPECT_LE(f1, 1.0);
  }
  const json local = LocalReport(result["config"]);
  ASSERT_TRUE(local.is_object());
  EXPECT_EQ(result["predicted_learner_order"], local["predicted_learner_order"]);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(WithoutCpu(result["ranking"][i]["learnability"]), WithoutCpu(local["ranking"][i]["learnability"]));
  }
}

}  // namespace
}  // namespace ra::service
