#include "sim/env_config.h"
#include "sim/track.h"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

namespace ra::sim {
namespace {

TEST(EnvConfig, DefaultsAreTheSpecsAndValid) {
  const EnvConfig c;
  EXPECT_EQ(c.speed, 10.0);
  EXPECT_EQ(c.lf, 1.2);
  EXPECT_EQ(c.lr, 1.6);
  EXPECT_EQ(c.dt, 0.1);
  EXPECT_EQ(c.delta_max, 0.5);
  EXPECT_EQ(c.lane_half_width, 1.5);
  EXPECT_EQ(c.max_steps, 1000);
  EXPECT_EQ(c.lookahead, 5.0);
  EXPECT_DOUBLE_EQ(c.kappa_max, 1.0 / 30);
  EXPECT_TRUE(c.Validate());
}

TEST(EnvConfig, RoundTripsThroughJson) {
  EnvConfig c;
  c.speed = 14.5;
  c.max_steps = 321;
  c.kappa_max = 0.02;
  auto back = EnvConfigFromJson(ToJson(c));
  ASSERT_TRUE(back) << back.error().message;
  EXPECT_EQ(ToJson(*back), ToJson(c));
}

void ExpectRejected(const nlohmann::json& j, const std::string& field) {
  auto r = EnvConfigFromJson(j);
  ASSERT_FALSE(r) << j.dump();
  EXPECT_EQ(r.error().field, field) << r.error().message;
  EXPECT_NE(r.error().message.find(field), std::string::npos) << r.error().message;
}

TEST(EnvConfig, RejectsBadFieldsNamingThem) {
  ExpectRejected({{"speed", 0}}, "env.speed");
  ExpectRejected({{"speed", -3}}, "env.speed");
  ExpectRejected({{"lane_half_width", 0}}, "env.lane_half_width");
  ExpectRejected({{"dt", -0.1}}, "env.dt");
  ExpectRejected({{"max_steps", 0}}, "env.max_steps");
  ExpectRejected({{"max_steps", 100001}}, "env.max_steps");
  ExpectRejected({{"speeed", 10}}, "env.speeed");
  ExpectRejected({{"speed", "fast"}}, "env.speed");
  ExpectRejected({{"max_steps", 1.5}}, "env.max_steps");
}

// A track too long to sample names the spacing when the spacing is absurd (issue 12's
// 1e-9 m job), and the episode length otherwise.
TEST(EnvConfig, TrackTooLongToSampleNamesTheFieldOutOfLine) {
  ExpectRejected({{"sample_spacing", 1e-9}}, "env.sample_spacing");
  ExpectRejected({{"speed", 1e-9}, {"lookahead", 1e-9}, {"sample_spacing", 1e-9}}, "env.sample_spacing");
  // The check counts what Track::Generate allocates, its 20 m margin included.
  const EnvConfig dflt;
  EXPECT_EQ(Track::Generate(3, dflt).points().size(), static_cast<std::size_t>(dflt.TrackSamples()));
  ExpectRejected({{"speed", 100}, {"max_steps", 100000}, {"sample_spacing", 0.01}}, "env.max_steps");
  EXPECT_TRUE(EnvConfigFromJson({{"speed", 100}, {"max_steps", 100000}, {"sample_spacing", 1}}));
}

TEST(EnvConfig, RejectsNaN) {
  EnvConfig c;
  c.lr = std::numeric_limits<double>::quiet_NaN();
  auto s = c.Validate();
  ASSERT_FALSE(s);
  EXPECT_EQ(s.error().field, "env.lr");
}

}  // namespace
}  // namespace ra::sim
