// One admission path for every job kind (issue 23, D4; docs/service.md, "Admission"): the
// rows GT-25, GT-25b, GT-32 and GS-4…GS-7 of the hostile-input run — a gate whose work or
// environment rank refuses was accepted — now get rank's 422, and every registered kind
// is refused an oversized body through the same caps. In-process server, throw-away store.
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "service/jobs/job_kind.h"
#include "service/jobs/job_work.h"
#include "service/jobs/work_caps.h"
#include "tests/service/test_server.h"

namespace ra::service {
namespace {

using nlohmann::json;
using testing::Json;
using testing::TestServer;

constexpr const char* kJson = "application/json";

json Reward(const std::string& name, const std::string& source) { return {{"name", name}, {"source", source}}; }

json Gate(json tracks, json mcts, json env) {
  return {{"kind", "gate"}, {"candidate", Reward("cand", "1-abs(d)")}, {"baseline", Reward("base", "1")},
          {"tracks", std::move(tracks)}, {"mcts", std::move(mcts)}, {"env", std::move(env)}};
}

// POST → (status, error.field, error.code); the job is cancelled should it be accepted.
struct Answer {
  int status = 0;
  std::string field, code, message;
};
Answer Submit(httplib::Client& c, const json& body) {
  auto r = c.Post("/v1/jobs", body.dump(), kJson);
  Answer a;
  if (!r) return a;
  a.status = r->status;
  const json j = Json(r);
  if (j.contains("error")) {
    a.field = j["error"].value("field", "");
    a.code = j["error"].value("code", "");
    a.message = j["error"].value("message", "");
  }
  if (r->status / 100 == 2 && j.contains("id")) {
    c.Post(("/v1/jobs/" + j["id"].get<std::string>() + "/cancel").c_str(), "", kJson);
  }
  return a;
}

// GT-25 (and GT-25b, the same job then cancelled: it is no longer accepted at all): every
// field within its own cap, the product 8000× --max-sim-steps.
TEST(SecurityAdmission, GT25_AGateOverTheTotalWorkCapIsRefusedLikeRank) {
  TestServer s;
  auto c = s.Client();
  const Answer a = Submit(c, Gate({{"seed", 0}, {"count", 1000}}, {{"iterations", 20000}, {"depth", 1000}},
                                  {{"max_steps", 10000}}));
  EXPECT_EQ(a.status, 422) << a.message;
  EXPECT_EQ(a.code, "over_limit");
  EXPECT_NE(a.message.find("--max-sim-steps"), std::string::npos) << a.message;
  // The same work as a rank job gets the same answer: one path.
  const Answer r = Submit(c, {{"kind", "rank"},
                              {"rewards", {Reward("cand", "1-abs(d)"), Reward("base", "1")}},
                              {"tracks", {{"seed", 0}, {"count", 1000}}},
                              {"mcts", {{"iterations", 20000}, {"depth", 1000}}},
                              {"env", {{"max_steps", 10000}}}});
  EXPECT_EQ(r.status, a.status);
  EXPECT_EQ(r.code, a.code);
  EXPECT_EQ(r.field, a.field);
}

// GT-25b: nothing of that job reaches a worker: the queue stays empty.
TEST(SecurityAdmission, GT25b_TheRefusedGateNeverHoldsAWorker) {
  TestServer s;
  auto c = s.Client();
  const Answer a = Submit(c, Gate({{"seed", 0}, {"count", 1000}}, {{"iterations", 20000}, {"depth", 1000}},
                                  {{"max_steps", 10000}}));
  ASSERT_EQ(a.status, 422);
  const json jobs = Json(c.Get("/v1/jobs"));
  ASSERT_TRUE(jobs.contains("jobs"));
  EXPECT_TRUE(jobs["jobs"].empty()) << jobs.dump();
}

// GT-32: a sim_steps budget of 10^7 per decision × 10 000 steps × 1000 tracks.
TEST(SecurityAdmission, GT32_AGateWithAHugeSimStepBudgetIsRefused) {
  TestServer s;
  auto c = s.Client();
  const Answer a = Submit(c, Gate({{"seed", 0}, {"count", 1000}}, {{"budget", "sim_steps"}, {"sim_steps", 10000000}},
                                  {{"max_steps", 10000}}));
  EXPECT_EQ(a.status, 422) << a.message;
  EXPECT_EQ(a.code, "over_limit");
}

// GS-4…GS-7: environments rank refuses as physically senseless are refused for gate too,
// naming the field.
void ExpectSenselessGateEnvRefused(const char* field, double value) {
  TestServer s;
  auto c = s.Client();
  const Answer a = Submit(c, Gate({{"seed", 0}, {"count", 2}}, {{"iterations", 5}, {"depth", 5}},
                                  {{"max_steps", 10}, {field, value}}));
  EXPECT_EQ(a.status, 422) << field << ": " << a.message;
  EXPECT_EQ(a.field, std::string("env.") + field) << a.message;
}
TEST(SecurityAdmission, GS4_GateDtOneMicrosecondIsRefused) { ExpectSenselessGateEnvRefused("dt", 1e-6); }
TEST(SecurityAdmission, GS5_GateLookaheadOfAThousandKmIsRefused) { ExpectSenselessGateEnvRefused("lookahead", 1e6); }
TEST(SecurityAdmission, GS6_GateLaneHalfWidthOfAThousandKmIsRefused) {
  ExpectSenselessGateEnvRefused("lane_half_width", 1e6);
}
TEST(SecurityAdmission, GS7_GateSegmentMinOfANanometreIsRefused) { ExpectSenselessGateEnvRefused("segment_min", 1e-9); }

// Every kind the server runs, each with a body over the shared caps: refused with 422.
// A kind added later without an entry here fails the last check, so it gets one.
TEST(SecurityAdmission, EveryKindIsRefusedAnOversizedBody) {
  TestServer s;
  auto c = s.Client();
  const json two = {Reward("a", "1-abs(d)"), Reward("b", "1")};
  const json one = {Reward("a", "1-abs(d)")};
  const json huge_rank = {{"tracks", {{"seed", 0}, {"count", 1000}}},
                          {"mcts", {{"iterations", 20000}, {"depth", 1000}}},
                          {"env", {{"max_steps", 10000}}}};
  std::map<std::string, json> bodies;
  bodies["rank"] = huge_rank;
  bodies["rank"]["rewards"] = two;
  bodies["gate"] = Gate(huge_rank["tracks"], huge_rank["mcts"], huge_rank["env"]);
  bodies["tune"] = huge_rank;
  bodies["tune"]["rewards"] = one;
  bodies["train"] = {{"rewards", one}, {"dqn", {{"hidden", {1024, 1024, 1024, 1024, 1024, 1024, 1024, 1024}}}}};
  bodies["mpc"] = {{"rewards", one}, {"env", {{"dt", 1e-6}}}};
  bodies["study"] = {{"rewards", two}, {"study", {{"train_seeds", 1000}, {"dqn_steps", 1000000}}}};
  bodies["compare"] = {{"rewards", two}, {"compare", {{"tracks", 100000}, {"transitions", 100000000}}},
                       {"env", {{"max_steps", 100000}}}};
  bodies["test"] = {{"duration_ms", 600000}};  // the test kind's own cap (it runs no simulator)
  for (auto& [kind, body] : bodies) {
    body["kind"] = kind;
    const Answer a = Submit(c, body);
    EXPECT_EQ(a.status, 422) << kind << ": " << a.code << " " << a.message;
  }
  for (const std::string& kind : s.service().kinds().Names()) {
    EXPECT_TRUE(bodies.contains(kind)) << "kind " << kind << " has no oversized body in this test";
  }
}

// The compare kind's environment goes through the same sense checks as rank's, and its
// simulator steps through the same --max-sim-steps (a server with a small cap).
TEST(SecurityAdmission, ACompareJobIsAdmittedThroughTheSharedCaps) {
  TestServer s;
  auto c = s.Client();
  const json two = {Reward("a", "1-abs(d)"), Reward("b", "1")};
  const Answer senseless = Submit(c, {{"kind", "compare"}, {"rewards", two}, {"env", {{"dt", 1e-6}}}});
  EXPECT_EQ(senseless.status, 422) << senseless.message;
  EXPECT_EQ(senseless.field, "env.dt") << senseless.message;
  JobWork work;
  const JobKind* kind = s.service().kinds().Find("compare");
  ASSERT_NE(kind, nullptr);
  const json config = {{"kind", "compare"}, {"rewards", two},
                       {"compare", {{"tracks", 200}, {"transitions", 200000}}}, {"env", {{"max_steps", 10000}}}};
  ASSERT_TRUE(kind->DeclareWork(config, work));
  JobLimits small;
  small.max_sim_steps = 1e6;
  auto refused = AdmitWork(work, small, "compare");
  ASSERT_FALSE(refused);
  EXPECT_EQ(refused.error().code, "over_limit");
  EXPECT_NE(refused.error().message.find("--max-sim-steps"), std::string::npos) << refused.error().message;
  EXPECT_TRUE(AdmitWork(work, JobLimits{}, "compare"));
}

// Rows PV1–PV6: the predictive-validity study job (issue 25) and the learnability field
// under hostile input. Each is refused with a 422 naming what is wrong, before any work.
json Rewards(int n) {
  json out = json::array();
  for (int i = 0; i < n; ++i) out.push_back(Reward("r" + std::to_string(i), "1-abs(d)*" + std::to_string(i + 1)));
  return out;
}
json Predictive(int rewards, json study) {
  study["kind"] = "predictive-validity";
  return {{"kind", "study"}, {"rewards", Rewards(rewards)}, {"study", std::move(study)}};
}

TEST(SecurityAdmission, PV1_ThePredictiveStudyAtEveryFieldsMaximumIsOverTheWorkCaps) {
  TestServer s;
  auto c = s.Client();
  const Answer a = Submit(c, Predictive(64, {{"speeds", {10, 20, 30, 40, 50, 60, 70, 80}},
                                            {"tracks", {{"seed", 0}, {"count", 1000}}},
                                            {"dqn_steps", 2000000}, {"train_seeds", 20},
                                            {"iterations", 20000}, {"depth", 1000}, {"max_steps", 10000}}));
  EXPECT_EQ(a.status, 422) << a.message;
  EXPECT_EQ(a.code, "over_limit") << a.message;
  EXPECT_NE(a.message.find("--max-"), std::string::npos) << a.message;
}

TEST(SecurityAdmission, PV2_AnUnknownOrNonStringStudyKindNamesStudyKind) {
  TestServer s;
  auto c = s.Client();
  for (const json& kind : {json("predictive"), json(7), json(nullptr), json::array({"predictive-validity"})}) {
    const Answer a = Submit(c, {{"kind", "study"}, {"rewards", Rewards(2)}, {"study", {{"kind", kind}}}});
    EXPECT_EQ(a.status, 422) << kind.dump() << ": " << a.message;
    EXPECT_EQ(a.field, "study.kind") << kind.dump() << ": " << a.message;
  }
}

TEST(SecurityAdmission, PV3_MoreRewardsThanTheStudyCapAreRefused) {
  TestServer s;
  auto c = s.Client();
  const Answer a = Submit(c, Predictive(65, json::object()));
  EXPECT_EQ(a.status, 422) << a.message;
  EXPECT_EQ(a.field, "rewards") << a.message;
  // The ladder study keeps its own, smaller cap.
  const Answer ladder =
      Submit(c, {{"kind", "study"}, {"rewards", Rewards(17)}, {"study", {{"speed_ladder", {{"axis", "speed"}, {"levels", {10, 30}}}}}}});
  EXPECT_EQ(ladder.status, 422) << ladder.message;
  EXPECT_EQ(ladder.field, "rewards") << ladder.message;
}

TEST(SecurityAdmission, PV4_LearnabilityOnThePredictiveStudyIsRefusedNotIgnored) {
  TestServer s;
  auto c = s.Client();
  json body = Predictive(2, json::object());
  body["learnability"] = true;
  const Answer a = Submit(c, body);
  EXPECT_EQ(a.status, 422) << a.message;
  EXPECT_EQ(a.field, "learnability") << a.message;
}

TEST(SecurityAdmission, PV5_SenselessPredictiveFieldsNameTheirField) {
  TestServer s;
  auto c = s.Client();
  const std::vector<std::pair<json, std::string>> rows = {
      {{{"speeds", {50, 10}}}, "study.speeds"},
      {{{"speeds", {10}}}, "study.speeds"},
      {{{"speeds", {10, 1e300}}}, "study.speeds"},
      {{{"train_seeds", 0}}, "study.train_seeds"},
      {{{"train_seeds", "3"}}, "study.train_seeds"},
      {{{"probe_fraction", 1.0}}, "study.probe_fraction"},
      {{{"dqn_steps", -1}}, "study.dqn_steps"},
      {{{"no_such_field", 1}}, "study.no_such_field"},
  };
  for (const auto& [study, field] : rows) {
    const Answer a = Submit(c, Predictive(2, study));
    EXPECT_EQ(a.status, 422) << study.dump() << ": " << a.message;
    EXPECT_EQ(a.field, field) << study.dump() << ": " << a.message;
  }
}

TEST(SecurityAdmission, PV6_ANonBooleanLearnabilityIsRefusedByEveryKindThatTakesIt) {
  TestServer s;
  auto c = s.Client();
  std::vector<json> bodies = {{{"kind", "rank"}, {"rewards", Rewards(2)}},
                              {{"kind", "study"}, {"rewards", Rewards(2)}},
                              Gate({{"seed", 0}, {"count", 2}}, json::object(), json::object())};
  for (json& body : bodies) {
    for (const json& value : {json(1), json("true"), json(nullptr), json::object()}) {
      body["learnability"] = value;
      const Answer a = Submit(c, body);
      EXPECT_EQ(a.status, 422) << body.dump() << ": " << a.message;
      EXPECT_EQ(a.field, "learnability") << body.dump() << ": " << a.message;
    }
  }
}

// By construction: the common path refuses a kind that declares no work.
TEST(SecurityAdmission, AKindThatDeclaresNoWorkIsNotAdmitted) {
  JobWork nothing;
  auto s = AdmitWork(nothing, JobLimits{}, "future");
  ASSERT_FALSE(s);
  EXPECT_EQ(s.error().code, "undeclared_work");
  nothing.no_simulation = true;
  EXPECT_TRUE(AdmitWork(nothing, JobLimits{}, "future"));
}

}  // namespace
}  // namespace ra::service
