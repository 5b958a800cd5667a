// A `study` job with "kind": "predictive-validity" (docs/service.md, docs/config.md): over
// real HTTP, served by the real binary whose worker processes run the planner episodes and
// the trainings as tasks, the result is the study's results.json as the CLI's function
// computes it on the same config and seeds (apart from the measured `*_cpu_s` and the
// command line), with results.md and the scatter plots as artifacts. Admission counts the
// learnability measurement and the probes, takes the whole reward suite (36), and keeps
// the ladder study's own reward cap.
#include <gtest/gtest.h>

#include <httplib.h>

#include <memory>
#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "experiments/predictive_validity/predictive_study.h"
#include "reward/compiled_reward.h"
#include "service/jobs/work_caps.h"
#include "tests/service/server_process.h"
#include "tests/service/test_util.h"

namespace ra::service {
namespace {

using nlohmann::json;

const std::vector<std::pair<std::string, std::string>> kRewards = {
    {"centering", "off_track ? -100 : 1 - abs(d)"},
    {"leaving_pays", "off_track ? 100 : 0"},
    {"survive", "off_track ? 0 : 1"},
};

// Seconds on purpose: 2 levels, 2 tracks, 1 seed, 2000 training steps, K = 10, 40 steps.
json TinyStudy() {
  return {{"kind", "predictive-validity"},
          {"speeds", {10, 20}},
          {"tracks", {{"seed", 0}, {"count", 2}}},
          {"dqn_steps", 2000},
          {"train_seeds", 1},
          {"iterations", 10},
          {"depth", 10},
          {"max_steps", 40},
          {"bootstrap", 100},
          {"learnability",
           {{"tracks", 2},
            {"planner_states", 2},
            {"random_states", 2},
            {"prefix_steps", 8},
            {"rollouts", 2},
            {"max_k", 2},
            {"bootstrap_resamples", 100}}}};
}

json Body(const json& study, std::size_t copies = 1) {
  json rewards = json::array();
  for (std::size_t i = 0; i < copies; ++i) {
    for (const auto& [name, source] : kRewards) {
      rewards.push_back({{"name", copies == 1 ? name : name + "_" + std::to_string(i)}, {"source", source}});
    }
  }
  return {{"kind", "study"}, {"rewards", rewards}, {"study", study}};
}

// Measured times and the command line are the only fields allowed to differ.
void StripMeasured(json& j) {
  if (j.is_object()) {
    j.erase("command_line");
    for (auto it = j.begin(); it != j.end();) {
      if (it.key().ends_with("cpu_s")) {
        it = j.erase(it);
      } else {
        StripMeasured(*it);
        ++it;
      }
    }
  } else if (j.is_array()) {
    for (auto& v : j) StripMeasured(v);
  }
}

// What `experiment predictive-validity` computes: RunPredictiveStudy on the job's config.
json CliResult(json study) {
  study.erase("kind");
  auto args = experiments::PredictiveArgsFromJson(study);
  EXPECT_TRUE(args) << args.error().message;
  if (!args) return nullptr;
  args->threads = 1;
  std::vector<experiments::StudyReward> rewards;
  for (const auto& [name, source] : kRewards) {
    auto compiled = reward::Compile(source);
    EXPECT_TRUE(compiled);
    if (!compiled) return nullptr;
    args->specs.push_back(name);
    rewards.push_back({name, name, std::make_shared<const reward::CompiledReward>(std::move(*compiled))});
  }
  auto raw = experiments::RunPredictiveStudy(*args, rewards);
  EXPECT_TRUE(raw) << raw.error().message;
  if (!raw) return nullptr;
  return experiments::PredictiveJson(*raw, experiments::ScorePredictive(*raw));
}

json Parse(const httplib::Result& r) { return r ? json::parse(r->body, nullptr, false) : json(); }

TEST(PredictiveStudyJob, OverWorkersMatchesTheCli) {
  testing::TempDir dir;
  testing::ServerProcess server(dir.File("s.db"), dir.File("server.log"), {"--workers", "2"});
  ASSERT_GT(server.port(), 0);
  httplib::Client c("127.0.0.1", server.port());
  c.set_read_timeout(30, 0);
  auto posted = c.Post("/v1/jobs", Body(TinyStudy()).dump(), "application/json");
  ASSERT_TRUE(posted);
  ASSERT_EQ(posted->status, 202) << posted->body;
  const std::string id = Parse(posted).value("id", "");
  json job;
  // Long polls, each bounded by the server's 10 s wait: the job's end is the event.
  for (int i = 0; i < 60; ++i) {
    job = Parse(c.Get(("/v1/jobs/" + id + "?wait=10").c_str()));
    const std::string state = job.value("state", "");
    if (state == "succeeded" || state == "failed" || state == "cancelled") break;
  }
  ASSERT_EQ(job.value("state", ""), "succeeded") << job.dump();
  EXPECT_EQ(job["config"]["study"]["kind"], "predictive-validity");
  json result = job["result"];
  EXPECT_EQ(result.value("study", ""), "predictive-validity");
  json local = CliResult(job["config"]["study"]);
  ASSERT_TRUE(local.is_object());
  StripMeasured(result);
  StripMeasured(local);
  EXPECT_EQ(result, local);

  const json arts = Parse(c.Get(("/v1/jobs/" + id + "/artifacts").c_str()));
  std::set<std::string> names;
  for (const auto& a : arts["artifacts"]) names.insert(a.value("name", ""));
  EXPECT_TRUE(names.count("results.md")) << arts.dump();
  EXPECT_TRUE(names.count("scatter_10.svg")) << arts.dump();
  EXPECT_TRUE(names.count("scatter_areas.svg")) << arts.dump();
  auto md = c.Get(("/v1/jobs/" + id + "/artifacts/results.md").c_str());
  ASSERT_TRUE(md);
  EXPECT_NE(md->body.find("centering"), std::string::npos);
}

TEST(PredictiveStudyJob, WorkCapsCountLearnabilityAndProbes) {
  auto args = experiments::PredictiveArgsFromJson([] {
    json s = TinyStudy();
    s.erase("kind");
    return s;
  }());
  ASSERT_TRUE(args) << args.error().message;
  auto work = EstimatePredictiveWork(*args, 3);
  ASSERT_TRUE(work);
  EXPECT_GT(work->planner_sim_steps, 0);
  EXPECT_GT(work->learnability_sim_steps, 0);
  // 3 rewards × 2 levels steering agents and 3 paper-faithful agents, 2000 steps each.
  EXPECT_EQ(work->train_steps, 9 * 2000);

  JobLimits limits;
  EXPECT_TRUE(CheckPredictiveWork(*args, 3, limits));
  // A cap the planner alone fits under: the learnability measurement tips it over.
  limits.max_sim_steps = work->planner_sim_steps + work->learnability_sim_steps / 2;
  auto over = CheckPredictiveWork(*args, 3, limits);
  ASSERT_FALSE(over);
  EXPECT_EQ(over.error().code, "over_limit");
  EXPECT_EQ(over.error().field, "study.tracks.count");
  // The probes' evaluations count: a study-work cap between the trainings with and
  // without them refuses.
  limits = JobLimits{};
  auto units = experiments::PredictiveTrainingUnits(*args, 3);
  ASSERT_TRUE(units);
  double trainings = 0, probes = 0;
  for (const auto& u : *units) {
    trainings += DqnWork(u.config, args->tracks, args->max_steps);
    if (u.probe_at > 0) {
      probes += DqnWork(u.config, 2 * args->tracks, args->max_steps) - DqnWork(u.config, args->tracks, args->max_steps);
    }
  }
  ASSERT_GT(probes, 0);
  limits.max_study_work = trainings + probes / 2;
  auto over_work = CheckPredictiveWork(*args, 3, limits);
  ASSERT_FALSE(over_work);
  EXPECT_EQ(over_work.error().field, "study.train_seeds");
}

TEST(PredictiveStudyJob, AdmissionTakesTheSuiteAndKeepsTheLadderCap) {
  testing::TempDir dir;
  testing::ServerProcess server(dir.File("s.db"), dir.File("server.log"), {"--workers", "1"});
  ASSERT_GT(server.port(), 0);
  httplib::Client c("127.0.0.1", server.port());
  const auto post = [&](const json& body) { return c.Post("/v1/jobs", body.dump(), "application/json"); };
  // 36 rewards (the whole suite's count) pass the reward count: with 2160 agents of 10^6
  // steps each they stop at the study-work cap, which names the study's field.
  json big = TinyStudy();
  big["train_seeds"] = 20;
  big["dqn_steps"] = 1000000;
  auto r = post(Body(big, 12));
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 422) << r->body;
  EXPECT_EQ(Parse(r)["error"].value("field", ""), "study.train_seeds") << r->body;
  // 65 rewards: over the study's reward cap.
  json many = Body(TinyStudy(), 22);
  many["rewards"].erase(many["rewards"].size() - 1);
  r = post(many);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 422) << r->body;
  EXPECT_EQ(Parse(r)["error"].value("field", ""), "rewards") << r->body;
  // The ladder study ranks every reward together: its cap stays the per-job one.
  json ladder = Body({{"speed_ladder", {{"axis", "speed"}, {"levels", {10, 20}}}}}, 6);
  r = post(ladder);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 422) << r->body;
  EXPECT_EQ(Parse(r)["error"].value("field", ""), "rewards") << r->body;
  // An unknown study kind and a bad field name their field.
  json bad = TinyStudy();
  bad["kind"] = "ladders";
  r = post(Body(bad));
  ASSERT_TRUE(r);
  EXPECT_EQ(Parse(r)["error"].value("field", ""), "study.kind") << r->body;
  bad = TinyStudy();
  bad["learnability"]["max_k"] = 9;
  r = post(Body(bad));
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 422) << r->body;
  EXPECT_EQ(Parse(r)["error"].value("field", "").rfind("study.learnability", 0), 0u) << r->body;
}

}  // namespace
}  // namespace ra::service
