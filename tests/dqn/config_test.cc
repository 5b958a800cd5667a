#include "dqn/dqn_config.h"

#include <gtest/gtest.h>

namespace ra::dqn {
namespace {

TEST(DqnConfig, DefaultsAreTheSpecs) {
  const DqnConfig c;
  EXPECT_EQ(c.LayerSizes(), (std::vector<int>{10, 64, 64, 3}));
  EXPECT_DOUBLE_EQ(c.lr, 5e-4);
  EXPECT_DOUBLE_EQ(c.gamma, 0.99);
  EXPECT_EQ(c.replay_capacity, 100000);
  EXPECT_EQ(c.batch_size, 64);
  EXPECT_EQ(c.learning_starts, 1000);
  EXPECT_EQ(c.train_every, 1);
  EXPECT_EQ(c.target_update_every, 1000);
  EXPECT_DOUBLE_EQ(c.tau, 1.0);
  EXPECT_DOUBLE_EQ(c.epsilon_start, 1.0);
  EXPECT_DOUBLE_EQ(c.epsilon_end, 0.05);
  EXPECT_DOUBLE_EQ(c.epsilon_fraction, 0.4);
  EXPECT_EQ(c.steps, 200000);
  EXPECT_TRUE(c.Validate());
}

TEST(DqnConfig, JsonRoundTrip) {
  DqnConfig c;
  c.hidden = {32, 16, 8};
  c.double_dqn = true;
  c.tau = 0.01;
  c.seed = 0xFFFFFFFFFFFFFFFFull;
  c.env.speed = 15;
  auto back = DqnConfigFromJson(ToJson(c));
  ASSERT_TRUE(back) << back.error().message;
  EXPECT_EQ(ToJson(*back), ToJson(c));
  EXPECT_EQ(back->hidden, c.hidden);
  EXPECT_EQ(back->seed, c.seed);
}

TEST(DqnConfig, RejectsUnknownKeysBadTypesAndOutOfRange) {
  auto expect_field = [](const char* json, const char* field) {
    auto r = DqnConfigFromJson(nlohmann::json::parse(json));
    ASSERT_FALSE(r) << json;
    EXPECT_EQ(r.error().field, field) << r.error().message;
  };
  expect_field(R"({"learning_rate": 1})", "dqn.learning_rate");
  expect_field(R"({"lr": "fast"})", "dqn.lr");
  expect_field(R"({"lr": 0})", "dqn.lr");
  expect_field(R"({"steps": 5000001})", "dqn.steps");
  expect_field(R"({"hidden": []})", "dqn.hidden");
  expect_field(R"({"hidden": [64, 0]})", "dqn.hidden");
  expect_field(R"({"hidden": "64"})", "dqn.hidden");
  expect_field(R"({"replay_capacity": 3000000})", "dqn.replay_capacity");
  expect_field(R"({"env": {"speed": -1}})", "env.speed");
  expect_field(R"({"env": {"sped": 1}})", "env.sped");
  expect_field(R"({"tau": 0})", "dqn.tau");
  expect_field(R"({"seed": -1})", "dqn.seed");
  EXPECT_FALSE(DqnConfigFromJson(nlohmann::json::array()));
}

}  // namespace
}  // namespace ra::dqn
