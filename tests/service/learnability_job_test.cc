// A rank job's "learnability": true (docs/learnability.md, docs/service.md): over real HTTP,
// the result carries the same learnability axis as `rank --learnability` computes with
// learnability::AttachLearnability on the same config and seeds; the key is in the
// normalised config only when true; a non-boolean is a 422 naming the field; a ladder
// job carries the axis too; so do gate jobs (on their two-row ranking) and ladder study
// jobs (on the speed ladder's ranking), through the same function as the CLI's; a rank
// job's admission counts the measurement's simulator steps.
#include <gtest/gtest.h>

#include <memory>
#include <vector>

#include "baselines/reference_policies.h"
#include "experiments/ranking_agreement/ladder_study.h"
#include "gate/gate.h"
#include "learnability/rank_axis.h"
#include "mcts/rank.h"
#include "reward/compiled_reward.h"
#include "learnability/learnability_config.h"
#include "service/jobs/learnability_axis.h"
#include "service/jobs/work_caps.h"
#include "tests/service/server_process.h"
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

std::shared_ptr<const reward::CompiledReward> Compiled(const char* source) {
  auto compiled = reward::Compile(source);
  EXPECT_TRUE(compiled) << source;
  return compiled ? std::make_shared<const reward::CompiledReward>(std::move(*compiled)) : nullptr;
}

// The axis's rows, predicted order and config against a local measurement's.
void ExpectSameAxis(const json& got, const json& local) {
  ASSERT_TRUE(local.is_object());
  ASSERT_EQ(got["ranking"].size(), local["ranking"].size()) << got.dump();
  for (std::size_t i = 0; i < local["ranking"].size(); ++i) {
    EXPECT_EQ(got["ranking"][i]["name"], local["ranking"][i]["name"]);
    ASSERT_TRUE(got["ranking"][i].contains("learnability")) << got["ranking"][i].dump();
    EXPECT_EQ(WithoutCpu(got["ranking"][i]["learnability"]), WithoutCpu(local["ranking"][i]["learnability"]));
  }
  EXPECT_EQ(got["predicted_learner_order"], local["predicted_learner_order"]);
  EXPECT_EQ(got["learner_order_rule"], local["learner_order_rule"]);
  EXPECT_EQ(got["learnability_config"], local["learnability_config"]);
}

void ExpectRefused(httplib::Client& c, const json& body) {
  auto r = c.Post("/v1/jobs", body.dump(), "application/json");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 422) << r->body;
  EXPECT_EQ(testing::Json(r)["error"].value("field", ""), "learnability") << r->body;
}

TEST(LearnabilityJob, GateJobCarriesTheAxisOfItsRanking) {
  testing::TestServer s;
  auto c = s.Client();
  const json body = {{"kind", "gate"},
                     {"candidate", {{"name", "center"}, {"source", kCenter}}},
                     {"baseline", {{"name", "survive"}, {"source", kSurvive}}},
                     {"tracks", {{"seed", 0}, {"count", 2}}},
                     {"mcts", {{"iterations", 20}}},
                     {"env", {{"max_steps", 60}}},
                     {"learnability", true}};
  const json job = testing::WaitForJob(c, testing::SubmitJob(c, body).value("id", ""));
  ASSERT_EQ(job.value("state", ""), "succeeded") << job.dump();
  EXPECT_EQ(job["config"]["learnability"], true);
  ASSERT_TRUE(job["result"].contains("verdict")) << job["result"].dump();

  json gate_keys = job["config"];
  for (const char* k : {"kind", "rewards", "learnability"}) gate_keys.erase(k);
  auto config = gate::GateConfigFromJson(gate_keys);
  ASSERT_TRUE(config) << config.error().message;
  config->rank.threads = 1;
  auto report = gate::RunGate({"center", Compiled(kCenter)}, {"survive", Compiled(kSurvive)}, *config);
  ASSERT_TRUE(report) << report.error().message;
  ASSERT_NE(report->ranked, nullptr);
  auto local = LearnabilityAxis(*report->ranked, {{"candidate", Compiled(kCenter)}, {"baseline", Compiled(kSurvive)}});
  ASSERT_TRUE(local) << local.error().message;
  ExpectSameAxis(job["result"], *local);

  json plain = body;
  plain.erase("learnability");
  const json without = testing::WaitForJob(c, testing::SubmitJob(c, plain).value("id", ""));
  ASSERT_EQ(without.value("state", ""), "succeeded") << without.dump();
  EXPECT_FALSE(without["config"].contains("learnability"));
  EXPECT_FALSE(without["result"].contains("predicted_learner_order"));
  for (const json& bad : {json(1), json("yes")}) {
    json b = body;
    b["learnability"] = bad;
    ExpectRefused(c, b);
  }
}

TEST(LearnabilityJob, LadderStudyJobCarriesTheAxisAtItsBaseConfig) {
  testing::TestServer s;
  auto c = s.Client();
  const json study = {{"speed_ladder", {{"axis", "speed"}, {"levels", {10, 20}}}},
                      {"budget_ladder", {{"axis", "iterations"}, {"levels", {5, 10}}}},
                      {"dqn_checkpoints", {1000, 2000}},
                      {"tracks", {{"seed", 0}, {"count", 2}}},
                      {"dqn_steps", 1000},
                      {"train_seeds", 2},
                      {"iterations", 10},
                      {"max_steps", 30},
                      {"bootstrap", 100}};
  const json body = {{"kind", "study"},
                     {"rewards", {{{"name", "survive"}, {"source", kSurvive}}, {{"name", "center"}, {"source", kCenter}}}},
                     {"study", study},
                     {"learnability", true}};
  const json job = testing::WaitForJob(c, testing::SubmitJob(c, body).value("id", ""));
  ASSERT_EQ(job.value("state", ""), "succeeded") << job.dump();
  EXPECT_EQ(job["config"]["learnability"], true);
  const json& result = job["result"];
  ASSERT_TRUE(result.contains("rollouts")) << "the study's own results are still there";
  ASSERT_TRUE(result.contains("learnability")) << result.dump();

  auto args = experiments::LadderStudyArgsFromJson(job["config"]["study"]);
  ASSERT_TRUE(args) << args.error().message;
  mcts::RankConfig rc = experiments::StudyRankConfig(*args, mcts::RolloutPolicy::kRandom, false);
  rc.threads = 1;
  auto report = mcts::Rank({{"survive", Compiled(kSurvive)}, {"center", Compiled(kCenter)}}, rc);
  ASSERT_TRUE(report) << report.error().message;
  auto local = LearnabilityAxis(*report, {{"survive", Compiled(kSurvive)}, {"center", Compiled(kCenter)}});
  ASSERT_TRUE(local) << local.error().message;
  ExpectSameAxis(result["learnability"], *local);

  json bad = body;
  bad["learnability"] = "true";
  ExpectRefused(c, bad);
  // The predictive-validity study measures learnability always: the flag is refused.
  json predictive = body;
  predictive["study"] = {{"kind", "predictive-validity"}, {"speeds", {10, 20}}};
  ExpectRefused(c, predictive);
}

// A --max-sim-steps the ranking alone fits under: the learnability measurement tips the
// same rank job over it, and the refusal says so.
TEST(LearnabilityJob, RankJobAdmissionCountsTheMeasurement) {
  json engine = LearnJob();
  for (const char* k : {"kind", "rewards", "analysis", "learnability"}) engine.erase(k);
  auto rank = mcts::RankConfigFromJson(engine);
  ASSERT_TRUE(rank) << rank.error().message;
  const double ranking = RankSimSteps(*rank, 2);
  const double learn =
      2 * learnability::LearnabilitySimSteps({}, rank->mcts.iterations, rank->mcts.depth, rank->tracks);
  ASSERT_GT(learn, 0);
  const double cap = ranking + learn / 2;
  testing::TempDir dir;
  testing::ServerProcess server(dir.File("s.db"), dir.File("server.log"),
                                {"--workers", "1", "--max-sim-steps", std::to_string(cap)});
  ASSERT_GT(server.port(), 0);
  httplib::Client c("127.0.0.1", server.port());
  auto refused = c.Post("/v1/jobs", LearnJob().dump(), "application/json");
  ASSERT_TRUE(refused);
  EXPECT_EQ(refused->status, 422) << refused->body;
  const json error = testing::Json(refused)["error"];
  EXPECT_EQ(error.value("code", ""), "over_limit") << refused->body;
  EXPECT_NE(error.value("message", "").find("measuring learnability"), std::string::npos) << refused->body;
  json plain = LearnJob();
  plain.erase("learnability");
  auto accepted = c.Post("/v1/jobs", plain.dump(), "application/json");
  ASSERT_TRUE(accepted);
  EXPECT_EQ(accepted->status, 202) << accepted->body;
}

}  // namespace
}  // namespace ra::service
