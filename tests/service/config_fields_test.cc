// The config field tables (common/config_fields.h) and the settings table of `serve` and
// `worker` against what is written from them by hand: the Markdown tables in docs/*.md
// (between `<!-- fields:NAME -->` and `<!-- /fields -->`) must equal the generated text, and the OpenAPI schemas of
// api_spec/openapi.yaml must agree with the tables (names, types, bounds, enums, defaults).
// RA_WRITE_DOCS=1 rewrites the docs' blocks from the tables; the failure message of the
// OpenAPI test prints the schema to paste (RA_DUMP_SCHEMAS=FILE writes them all as JSON).
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "baselines/mpc_config.h"
#include "dqn/dqn_config.h"
#include "experiments/predictive_validity/predictive_study.h"
#include "experiments/ranking_agreement/ladder_study.h"
#include "learnability/learnability_config.h"
#include "mcts/ladder_config.h"
#include "mcts/mcts_config.h"
#include "mcts/rank.h"
#include "service/service_settings.h"
#include "sim/env_config.h"
#include "sim/tracks_json.h"
#include "tests/service/openapi_spec.h"

namespace ra::service {
namespace {

using nlohmann::json;

struct TableView {
  std::string markdown;  // docs block
  json schema;           // generated OpenAPI schema
  std::string spec;      // the component of openapi.yaml it must agree with
  bool exact = true;     // false: the spec object may hold other keys too (JobRequest)
};

const std::map<std::string, TableView>& Tables() {
  static const std::map<std::string, TableView> tables = [] {
    std::map<std::string, TableView> t;
    t["env"] = {config::MarkdownTable(sim::EnvConfigFields()), config::OpenApiSchema(sim::EnvConfigFields()), "EnvConfig"};
    t["mcts"] = {config::MarkdownTable(mcts::MctsConfigFields()), config::OpenApiSchema(mcts::MctsConfigFields()),
                 "MctsConfig"};
    t["dqn"] = {config::MarkdownTable(dqn::DqnConfigFields()), config::OpenApiSchema(dqn::DqnConfigFields()),
                "DqnConfig"};
    t["mpc"] = {config::MarkdownTable(baselines::MpcConfigFields()),
                config::OpenApiSchema(baselines::MpcConfigFields()), "MpcConfig"};
    t["ladder"] = {config::MarkdownTable(mcts::LadderConfigFields()),
                   config::OpenApiSchema(mcts::LadderConfigFields()), "LadderRequest"};
    // The tracks' defaults differ per job kind; the docs and the spec show a ranking's.
    const sim::TrackSet rank_tracks{0, mcts::RankConfig{}.tracks};
    t["tracks"] = {config::MarkdownTable(sim::TrackSetFields(), rank_tracks),
                   config::OpenApiSchema(sim::TrackSetFields(), rank_tracks), "Tracks"};
    t["study"] = {config::MarkdownTable(experiments::LadderStudyFields()),
                  config::OpenApiSchema(experiments::LadderStudyFields()), "StudyConfig"};
    // The predictive-validity study's config; the spec's object also holds its "kind".
    t["predictive_study"] = {config::MarkdownTable(experiments::PredictiveStudyFields()),
                             config::OpenApiSchema(experiments::PredictiveStudyFields()), "PredictiveStudyConfig",
                             false};
    t["learnability"] = {config::MarkdownTable(learnability::LearnabilityConfigFields()),
                         config::OpenApiSchema(learnability::LearnabilityConfigFields()), "LearnabilityConfig"};
    t["rank"] = {config::MarkdownTable(mcts::RankConfigFields()), config::OpenApiSchema(mcts::RankConfigFields()),
                 "JobRequest", false};
    // The flags of `serve` and `worker` (service/service_settings.h): docs only, no schema.
    t["settings"] = {SettingsMarkdownTable(), json(), ""};
    return t;
  }();
  return tables;
}

constexpr std::string_view kOpen = "<!-- fields:";
constexpr std::string_view kClose = "<!-- /fields -->";

std::string Read(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(ConfigFields, DocsTablesAreTheGeneratedOnes) {
  const bool write = std::getenv("RA_WRITE_DOCS") != nullptr;
  std::map<std::string, int> seen;
  for (const auto& entry : std::filesystem::directory_iterator(std::string(RA_SOURCE_DIR) + "/docs")) {
    if (entry.path().extension() != ".md") continue;
    std::string text = Read(entry.path());
    bool changed = false;
    for (std::size_t at = text.find(kOpen); at != std::string::npos; at = text.find(kOpen, at + 1)) {
      const std::size_t name_end = text.find(" -->", at);
      ASSERT_NE(name_end, std::string::npos) << entry.path();
      const std::string name = text.substr(at + kOpen.size(), name_end - at - kOpen.size());
      const std::size_t body = text.find('\n', name_end) + 1;
      const std::size_t close = text.find(kClose, body);
      ASSERT_NE(close, std::string::npos) << entry.path() << ": " << name << " has no " << kClose;
      ++seen[name];
      auto it = Tables().find(name);
      ASSERT_NE(it, Tables().end()) << entry.path() << ": no field table named " << name;
      if (text.substr(body, close - body) == it->second.markdown) continue;
      if (write) {
        text.replace(body, close - body, it->second.markdown);
        changed = true;
      } else {
        ADD_FAILURE() << entry.path() << ": the " << name << " table differs from its field table; "
                      << "RA_WRITE_DOCS=1 rewrites it. Generated:\n" << it->second.markdown;
      }
    }
    if (changed) std::ofstream(entry.path(), std::ios::binary) << text;
  }
  for (const auto& [name, view] : Tables()) EXPECT_EQ(seen[name], 1) << "docs/*.md blocks of table " << name;
}

// The schema without descriptions (prose may say more than the doc line).
json Shape(json s) {
  if (s.is_object()) {
    s.erase("description");
    for (auto& [k, v] : s.items()) v = Shape(v);
  }
  return s;
}

TEST(ConfigFields, OpenApiSchemasAgreeWithTheTables) {
  const json& schemas = testing::Spec().at("components").at("schemas");
  if (const char* dump = std::getenv("RA_DUMP_SCHEMAS")) {  // {spec name: generated schema}
    json all = json::object();
    for (const auto& [name, view] : Tables()) {
      if (!view.spec.empty()) all[view.spec] = view.schema;
    }
    std::ofstream(dump) << all.dump(2);
  }
  for (const auto& [name, view] : Tables()) {
    if (view.spec.empty()) continue;  // a docs-only table
    SCOPED_TRACE(name + " → " + view.spec);
    ASSERT_TRUE(schemas.contains(view.spec)) << "paste:\n    " << view.spec << ":\n" << view.schema.dump();
    const json& spec = schemas.at(view.spec);
    if (view.exact) {
      EXPECT_EQ(Shape(spec), Shape(view.schema)) << "generated:\n" << view.schema.dump();
      continue;
    }
    for (const auto& [field, prop] : view.schema.at("properties").items()) {
      ASSERT_TRUE(spec.at("properties").contains(field)) << field;
      EXPECT_EQ(Shape(spec.at("properties").at(field)), Shape(prop)) << field << " generated: " << prop.dump();
    }
  }
}

// Every field of every table: ToJson → FromJson is the identity, and reading the empty
// object over a base keeps the base.
TEST(ConfigFields, JsonRoundTripsAndKeepsTheBase) {
  mcts::RankConfig rank;
  rank.tracks = 7;
  rank.seed0 = 11;
  rank.env.speed = 12.5;
  rank.mcts.rollout = mcts::RolloutPolicy::kGreedy;
  rank.ladder = mcts::LadderConfig{mcts::LadderAxis::kIterations, {50, 100}, false};
  auto back = mcts::RankConfigFromJson(mcts::ToJson(rank));
  ASSERT_TRUE(back) << back.error().message;
  EXPECT_EQ(mcts::ToJson(*back).dump(), mcts::ToJson(rank).dump());
  auto kept = mcts::RankConfigFromJson(json::object(), rank);
  ASSERT_TRUE(kept);
  EXPECT_EQ(mcts::ToJson(*kept).dump(), mcts::ToJson(rank).dump());

  dqn::DqnConfig d;
  d.hidden = {32};
  d.env.max_steps = 77;
  auto dback = dqn::DqnConfigFromJson(json{{"lr", 0.01}}, d);
  ASSERT_TRUE(dback);
  EXPECT_EQ(dback->hidden, (std::vector<int>{32}));
  EXPECT_EQ(dback->env.max_steps, 77);
  EXPECT_EQ(dback->lr, 0.01);

  experiments::PredictiveArgs p;
  p.speeds = {10, 25, 40};
  p.paper_speed = 25;
  p.learnability.max_k = 2;
  p.rollout = mcts::RolloutPolicy::kGreedy;
  auto pback = experiments::PredictiveArgsFromJson(experiments::ToJson(p));
  ASSERT_TRUE(pback) << pback.error().message;
  EXPECT_EQ(experiments::ToJson(*pback), experiments::ToJson(p));
  auto pbad = experiments::PredictiveArgsFromJson(json{{"learnability", {{"rollouts", 1}}}});
  ASSERT_FALSE(pbad);
  EXPECT_EQ(pbad.error().field, "learnability.rollouts");

  baselines::MpcConfig m;
  m.mode = baselines::MpcMode::kReceding;
  auto mback = baselines::MpcConfigFromJson(baselines::ToJson(m));
  ASSERT_TRUE(mback);
  EXPECT_EQ(mback->mode, baselines::MpcMode::kReceding);
}

TEST(ConfigFields, ErrorsNameTheFieldAndTheRange) {
  auto speed = sim::EnvConfigFromJson(json{{"speed", -3}});
  ASSERT_FALSE(speed);
  EXPECT_EQ(speed.error().field, "env.speed");
  EXPECT_EQ(speed.error().message, "env.speed: must be in (0, 100], got -3");
  auto lr = dqn::DqnConfigFromJson(json{{"lr", 0}});
  ASSERT_FALSE(lr);
  EXPECT_EQ(lr.error().field, "dqn.lr");
  EXPECT_EQ(lr.error().message, "dqn.lr: must be in (0, 1], got 0");
  auto steps = sim::EnvConfigFromJson(json{{"max_steps", 0}});
  ASSERT_FALSE(steps);
  EXPECT_EQ(steps.error().message, "env.max_steps: must be in [1, 100000], got 0");
  auto mode = baselines::MpcConfigFromJson(json{{"mode", "partial"}});
  ASSERT_FALSE(mode);
  EXPECT_EQ(mode.error().field, "mpc.mode");
  EXPECT_EQ(mode.error().message, "mpc.mode: must be \"full\" or \"receding\", got \"partial\"");
  // sim_steps is checked only when it is the budget.
  EXPECT_TRUE(mcts::MctsConfigFromJson(json{{"sim_steps", 0}}));
  auto budget = mcts::MctsConfigFromJson(json{{"sim_steps", 0}, {"budget", "sim_steps"}});
  ASSERT_FALSE(budget);
  EXPECT_EQ(budget.error().field, "mcts.sim_steps");
}

}  // namespace
}  // namespace ra::service
