// `DqnConfig::frame_stack` (dqn/frame_stack.h): config, input layout, acting, training,
// checkpoints and learning-curve evaluations all follow it; k = 1 is the single-frame agent.
#include "dqn/frame_stack.h"

#include <cstring>
#include <memory>
#include <vector>

#include <gtest/gtest.h>

#include "dqn/checkpoint.h"
#include "dqn/dqn_config.h"
#include "dqn/dqn_policy.h"
#include "dqn/trainer.h"
#include "sim/lane_env.h"
#include "test_rewards.h"

namespace ra::dqn {
namespace {

std::shared_ptr<const reward::RewardFn> KeepLane() { return std::make_shared<testing::KeepLaneReward>(); }

DqnConfig Small(int frame_stack) {
  DqnConfig c;
  c.frame_stack = frame_stack;
  c.steps = 1500;
  c.learning_starts = 200;
  c.replay_capacity = 2000;
  c.target_update_every = 250;
  c.curve_every = 100;
  c.seed = 5;
  return c;
}

bool SameWeights(const Mlp& a, const Mlp& b) {
  return a.sizes() == b.sizes() &&
         std::memcmp(a.params().data(), b.params().data(), 4 * a.ParamCount()) == 0;
}

TEST(FrameStack, ConfigKeyShapesTheNetworkAndRoundTrips) {
  EXPECT_EQ(DqnConfig{}.frame_stack, 1);
  auto c = DqnConfigFromJson({{"frame_stack", 4}});
  ASSERT_TRUE(c) << c.error().message;
  EXPECT_EQ(c->frame_stack, 4);
  EXPECT_EQ(c->LayerSizes(), (std::vector<int>{40, 64, 64, 3}));
  EXPECT_EQ(ToJson(*c)["frame_stack"], 4);
  auto back = DqnConfigFromJson(ToJson(*c));
  ASSERT_TRUE(back);
  EXPECT_EQ(back->frame_stack, 4);
  auto steer = DqnConfigFromJson({{"frame_stack", 3}, {"observe_steering", true}});
  ASSERT_TRUE(steer);
  EXPECT_EQ(steer->LayerSizes().front(), 33);
  // A config written before the key existed reads as one frame.
  nlohmann::json old = ToJson(DqnConfig{});
  old.erase("frame_stack");
  auto legacy = DqnConfigFromJson(old);
  ASSERT_TRUE(legacy);
  EXPECT_EQ(legacy->frame_stack, 1);
}

TEST(FrameStack, BadValuesNameTheField) {
  for (const char* json : {R"({"frame_stack": 0})", R"({"frame_stack": 9})", R"({"frame_stack": -2})",
                           R"({"frame_stack": 2.5})", R"({"frame_stack": "4"})", R"({"frame_stack": true})"}) {
    auto r = DqnConfigFromJson(nlohmann::json::parse(json));
    ASSERT_FALSE(r) << json;
    EXPECT_EQ(r.error().field, "dqn.frame_stack") << json << ": " << r.error().message;
  }
  // Memory grows with k: the replay cap is on transitions × frames.
  auto big = DqnConfigFromJson({{"frame_stack", 4}, {"replay_capacity", 600000}});
  ASSERT_FALSE(big);
  EXPECT_EQ(big.error().field, "dqn.replay_capacity");
  EXPECT_TRUE(DqnConfigFromJson({{"frame_stack", 4}, {"replay_capacity", 500000}}));
}

TEST(FrameStack, InputSizeNamesItsShape) {
  for (int k = 1; k <= kMaxFrameStack; ++k) {
    for (bool steer : {false, true}) {
      const AgentInputShape shape{k, steer};
      EXPECT_EQ(ShapeOfInputSize(shape.Size()), shape) << k << " " << steer;
    }
  }
  EXPECT_FALSE(ShapeOfInputSize(0));
  EXPECT_FALSE(ShapeOfInputSize(12));
  EXPECT_FALSE(ShapeOfInputSize(90));  // 9 frames: above the cap
}

TEST(FrameStack, ResetFillsAndPushShiftsOldestFirst) {
  FrameStack s(AgentInputShape{3, false});
  std::vector<float> a(10, 1.0f), b(10, 2.0f), c(10, 3.0f), d(10, 4.0f);
  s.Reset(a);
  ASSERT_EQ(s.view().size(), 30u);
  for (float v : s.view()) EXPECT_EQ(v, 1.0f);
  s.Push(b);
  s.Push(c);
  s.Push(d);  // a drops out
  for (std::size_t i = 0; i < 30; ++i) EXPECT_EQ(s.view()[i], static_cast<float>(2 + i / 10)) << i;
  s.Reset(a);  // a new episode keeps nothing of the last one
  for (float v : s.view()) EXPECT_EQ(v, 1.0f);
}

// Frame i of the stack, as floats of the env's observation.
std::vector<float> AsFloats(const sim::Observation& o) { return {o.begin(), o.end()}; }
std::vector<float> FrameOf(std::span<const float> input, int i) {
  return {input.begin() + 10 * i, input.begin() + 10 * (i + 1)};
}

TEST(FrameStack, PolicyStacksAHandDrivenEpisode) {
  auto net = std::make_shared<Mlp>(std::vector<int>{40, 8, 3});
  Rng rng(1);
  net->InitUniform(rng);
  DqnPolicy policy(net);
  auto env = sim::LaneEnv::ForSeed(11, sim::EnvConfig{}, nullptr);
  std::vector<std::vector<float>> seen = {AsFloats(env.Reset())};
  policy.BeginEpisode(env);
  policy.Act(env);
  for (int f = 0; f < 4; ++f) EXPECT_EQ(FrameOf(policy.last_input(), f), seen[0]) << "first step, frame " << f;
  const int actions[] = {0, 0, 2, 1, 2};
  for (int t = 0; t < 5; ++t) {
    seen.push_back(AsFloats(env.Step(actions[t]).obs));
    policy.Act(env);
    // Oldest first; before the history is full the first observation pads the front.
    for (int f = 0; f < 4; ++f) {
      const int want = std::max(0, t + 1 - 3 + f);
      EXPECT_EQ(FrameOf(policy.last_input(), f), seen[static_cast<std::size_t>(want)])
          << "after step " << t + 1 << ", frame " << f;
    }
  }
  // The next episode starts again from k copies of its own first observation.
  const auto first = AsFloats(env.Reset(12));
  policy.BeginEpisode(env);
  policy.Act(env);
  for (int f = 0; f < 4; ++f) EXPECT_EQ(FrameOf(policy.last_input(), f), first);
}

TEST(FrameStack, ActTakesTheWholeStack) {
  auto net = std::make_shared<Mlp>(std::vector<int>{40, 3});
  Rng rng(2);
  net->InitUniform(rng);
  std::vector<double> in(40, 0.05);
  auto ok = Act(*net, in);
  ASSERT_TRUE(ok) << ok.error().message;
  auto one_frame = Act(*net, std::vector<double>(10, 0.05));
  ASSERT_FALSE(one_frame);
  EXPECT_NE(one_frame.error().message.find("40 numbers: 4 frames"), std::string::npos)
      << one_frame.error().message;
}

TEST(FrameStack, OneFrameTrainsBitIdenticallyToTheDefaultConfig) {
  // frame_stack 1 must be today's agent: asking for it explicitly changes nothing.
  DqnConfig plain = Small(1);
  auto explicit_one = DqnConfigFromJson({{"frame_stack", 1}}, plain);
  ASSERT_TRUE(explicit_one);
  DqnConfig defaulted = plain;
  auto a = Train(KeepLane(), defaulted);
  auto b = Train(KeepLane(), *explicit_one);
  ASSERT_TRUE(a) << a.error().message;
  ASSERT_TRUE(b);
  EXPECT_EQ(a->network.InputSize(), 10);
  EXPECT_TRUE(SameWeights(a->network, b->network));
  ASSERT_EQ(a->curve.episodes.size(), b->curve.episodes.size());
  EXPECT_EQ(a->curve.updates.back().loss, b->curve.updates.back().loss);
  // ...while four frames is a different agent on the same seeds.
  auto four = Train(KeepLane(), Small(4));
  ASSERT_TRUE(four);
  EXPECT_EQ(four->network.InputSize(), 40);
}

TEST(FrameStack, TrainsDeterministicallyAndEvaluationsLeaveTrainingAlone) {
  const DqnConfig c = Small(4);
  CurveEvaluation evals;
  evals.at_steps = {500, 1000, 1500};
  evals.plan.tracks = 3;
  evals.plan.env.max_steps = 200;
  evals.plan.threads = 1;
  auto a = Train(KeepLane(), c, {}, evals);
  evals.plan.threads = 2;
  auto b = Train(KeepLane(), c, {}, evals);
  auto plain = Train(KeepLane(), c);
  ASSERT_TRUE(a) << a.error().message;
  ASSERT_TRUE(b);
  ASSERT_TRUE(plain);
  EXPECT_TRUE(SameWeights(a->network, b->network));
  EXPECT_TRUE(SameWeights(a->network, plain->network));
  ASSERT_EQ(a->curve.evaluations.size(), 3u);
  EXPECT_TRUE(plain->curve.evaluations.empty());
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(a->curve.evaluations[i].step, evals.at_steps[i]);
    EXPECT_EQ(a->curve.evaluations[i].stats.steps, b->curve.evaluations[i].stats.steps);
    EXPECT_EQ(a->curve.evaluations[i].stats.mean_abs_d, b->curve.evaluations[i].stats.mean_abs_d);
  }
  // The last point is the final network on the same tracks.
  auto final_eval = Evaluate(std::make_shared<const Mlp>(a->network), "", KeepLane(), evals.plan);
  ASSERT_TRUE(final_eval);
  EXPECT_EQ(final_eval->steps, a->curve.evaluations.back().stats.steps);
  EXPECT_EQ(final_eval->mean_return, a->curve.evaluations.back().stats.mean_return);
  const nlohmann::json j = ToJson(a->curve);
  ASSERT_EQ(j["evaluations"].size(), 3u);
  EXPECT_EQ(j["evaluations"][1]["step"], 1000);
  EXPECT_FALSE(ToJson(plain->curve).contains("evaluations"));
}

TEST(FrameStack, BadEvaluationStepsAreRefusedBeforeTraining) {
  const DqnConfig c = Small(2);
  for (const std::vector<std::int64_t>& at :
       {std::vector<std::int64_t>{0}, {1501}, {500, 500}, {1000, 500}}) {
    CurveEvaluation evals;
    evals.at_steps = at;
    auto r = Train(KeepLane(), c, {}, evals);
    ASSERT_FALSE(r);
    EXPECT_EQ(r.error().field, "eval_at") << r.error().message;
  }
}

TEST(FrameStack, CheckpointKeepsFourFramesAndOldFilesReadAsOne) {
  DqnConfig c = Small(4);
  c.steps = 600;
  auto trained = Train(KeepLane(), c);
  ASSERT_TRUE(trained) << trained.error().message;
  Checkpoint cp;
  cp.config = c;
  cp.network = trained->network;
  cp.reward_name = "keep_lane";
  auto loaded = ParseCheckpoint(SerializeCheckpoint(cp));
  ASSERT_TRUE(loaded) << loaded.error().message;
  EXPECT_EQ(loaded->config.frame_stack, 4);
  EXPECT_EQ(loaded->network.InputSize(), 40);
  EXPECT_TRUE(SameWeights(loaded->network, trained->network));
  std::vector<double> in(40);
  for (std::size_t i = 0; i < in.size(); ++i) in[i] = 0.01 * static_cast<double>(i);
  auto q_saved = Act(trained->network, in);
  auto q_loaded = Act(loaded->network, in);
  ASSERT_TRUE(q_saved && q_loaded);
  EXPECT_EQ(q_saved->q, q_loaded->q);

  // A version-1 file from before frame_stack: the same bytes without the key load as k = 1.
  Checkpoint one;
  one.config = Small(1);
  one.network = Mlp(one.config.LayerSizes());
  std::string bytes = SerializeCheckpoint(one);
  std::uint32_t meta_len = 0;
  for (int i = 0; i < 4; ++i) meta_len |= std::uint32_t{static_cast<std::uint8_t>(bytes[12 + i])} << (8 * i);
  nlohmann::json meta = nlohmann::json::parse(bytes.substr(16, meta_len));
  ASSERT_EQ(meta["config"].erase("frame_stack"), 1u);
  const std::string new_meta = meta.dump();
  std::string old = bytes.substr(0, 12);
  for (int i = 0; i < 4; ++i) old.push_back(static_cast<char>((new_meta.size() >> (8 * i)) & 0xFF));
  old += new_meta;
  old += bytes.substr(16 + meta_len, bytes.size() - 16 - meta_len - 4);
  const std::uint32_t crc = Crc32(old);
  for (int i = 0; i < 4; ++i) old.push_back(static_cast<char>((crc >> (8 * i)) & 0xFF));
  auto legacy = ParseCheckpoint(old);
  ASSERT_TRUE(legacy) << legacy.error().message;
  EXPECT_EQ(legacy->config.frame_stack, 1);
  EXPECT_EQ(legacy->network.InputSize(), 10);
}

}  // namespace
}  // namespace ra::dqn
