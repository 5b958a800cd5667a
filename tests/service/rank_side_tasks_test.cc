// A rank job split into tasks sends its side work (every candidate's first-track
// trajectory, the reward analysis) out as tasks beside the episodes; the job's result,
// artifacts and simulator steps must be those of the job run whole, whatever order the
// tasks ran in, with a failing candidate (the analysis then runs on the coordinator) and
// with the analysis switched off.
#include <algorithm>
#include <map>
#include <random>

#include <gtest/gtest.h>

#include "common/run_control.h"
#include "service/jobs/job_kind.h"
#include "service/service_config.h"
#include "service/wire/json_text.h"

namespace ra::service {
namespace {

// Runs each batch's specs in a shuffled order through the JSON text workers exchange.
class ShuffledTasks final : public TaskRunner {
 public:
  ShuffledTasks(const JobKind& kind, const nlohmann::json& config, unsigned seed)
      : kind_(kind), config_(config), rng_(seed) {}

  Result<std::vector<nlohmann::json>> RunTasks(const std::vector<nlohmann::json>& specs,
                                               const std::function<void(int)>& progress) override {
    std::vector<std::size_t> order(specs.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::shuffle(order.begin(), order.end(), rng_);
    std::vector<nlohmann::json> out(specs.size());
    int finished = 0;
    for (std::size_t i : order) {
      const nlohmann::json spec = nlohmann::json::parse(DumpJson(specs[i]));
      if (spec.contains("task")) ++side_[spec.at("task").get<std::string>()];
      RunControl control;
      auto r = kind_.RunTask(JobContext{config_, control, 1, nullptr}, spec);
      if (!r) return std::unexpected(r.error());
      out[i] = nlohmann::json::parse(DumpJson(*r));
      if (progress) progress(++finished);
    }
    return out;
  }
  int ItemsPerTask() const override { return 3; }

  int Side(const std::string& task) const { return side_.contains(task) ? side_.at(task) : 0; }

 private:
  const JobKind& kind_;
  const nlohmann::json& config_;
  std::mt19937 rng_;
  std::map<std::string, int> side_;
};

void StripTimings(nlohmann::json& j) {
  if (j.is_object()) {
    for (const char* key : {"wall_s", "candidate_cpu_s", "cpu_s", "wall_seconds"}) j.erase(key);
    for (auto& [key, value] : j.items()) StripTimings(value);
  } else if (j.is_array()) {
    for (auto& value : j) StripTimings(value);
  }
}

// The job's output with timings removed: result, each artifact's name and bytes (the
// detailed report as JSON without timings), simulator steps.
std::string Comparable(const JobOutput& out) {
  nlohmann::json result = out.result;
  StripTimings(result);
  nlohmann::json j = {{"result", result}, {"sim_steps", out.sim_steps}, {"artifacts", nlohmann::json::array()}};
  for (const auto& a : out.artifacts) {
    std::string data = a.data;
    if (a.content_type == "application/json" && a.name == "report.json") {
      nlohmann::json report = nlohmann::json::parse(data);
      StripTimings(report);
      data = report.dump();
    }
    j["artifacts"].push_back({{"name", a.name}, {"kind", a.kind}, {"data", data}});
  }
  return j.dump();
}

nlohmann::json RankJobConfig(const JobKind& kind, bool with_failing, bool analysis) {
  nlohmann::json request = {{"tracks", {{"count", 4}, {"seed", 7}}},
                            {"mcts", {{"iterations", 20}, {"depth", 10}}},
                            {"env", {{"max_steps", 60}}},
                            {"references", false}};
  if (!analysis) request["analysis"] = false;
  auto config = kind.Normalize(request, JobLimits{});
  EXPECT_TRUE(config) << config.error().message;
  nlohmann::json rewards = {{{"name", "survival"}, {"source", "off_track ? 0 : 1"}},
                            {{"name", "centering"}, {"source", "off_track ? -100 : 1 - abs(d)"}},
                            {{"name", "speed_less"}, {"source", "off_track ? -10 : 1 - 0.5 * abs(psi)"}}};
  if (with_failing) rewards.push_back({{"name", "nan_off_center"}, {"source", "abs(d) > 0.3 ? 0/0 : 1 - abs(d)"}});
  (*config)["kind"] = "rank";
  (*config)["rewards"] = rewards;
  return *config;
}

struct Case {
  bool with_failing;
  bool analysis;
};

class RankSideTasks : public ::testing::TestWithParam<Case> {};

TEST_P(RankSideTasks, SameOutputAsTheJobRunWhole) {
  JobKindRegistry kinds;
  RegisterBuiltinKinds(kinds);
  const JobKind* kind = kinds.Find("rank");
  ASSERT_NE(kind, nullptr);
  const nlohmann::json config = RankJobConfig(*kind, GetParam().with_failing, GetParam().analysis);
  RunControl control;
  auto whole = kind->Run(JobContext{config, control, 1, nullptr});
  ASSERT_TRUE(whole) << whole.error().message;
  const std::string expected = Comparable(*whole);
  EXPECT_NE(expected.find("trajectories.csv"), std::string::npos);
  EXPECT_NE(expected.find("tree.json"), std::string::npos);
  EXPECT_EQ(expected.find("distance.svg") != std::string::npos, GetParam().analysis);
  const int candidates = static_cast<int>(config.at("rewards").size());
  // The failing candidate is left out of the ranking, so the analysis task's result (every
  // candidate) must not be used.
  EXPECT_EQ(static_cast<int>(whole->result.at("ranking").size()), candidates - (GetParam().with_failing ? 1 : 0));
  for (unsigned seed : {1u, 2u}) {
    ShuffledTasks tasks(*kind, config, seed);
    auto split = kind->Run(JobContext{config, control, 1, &tasks});
    ASSERT_TRUE(split) << split.error().message;
    EXPECT_EQ(Comparable(*split), expected) << "order seed " << seed;
    EXPECT_EQ(tasks.Side("first_track"), candidates);
    EXPECT_EQ(tasks.Side("analysis"), GetParam().analysis ? 1 : 0);
  }
}

INSTANTIATE_TEST_SUITE_P(Cases, RankSideTasks,
                         ::testing::Values(Case{false, true}, Case{true, true}, Case{false, false}));

}  // namespace
}  // namespace ra::service
