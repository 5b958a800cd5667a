#include "dqn/trainer.h"

#include <array>
#include <chrono>
#include <cmath>
#include <string>

#include "common/rng.h"
#include "dqn/agent_input.h"
#include "dqn/dqn_policy.h"
#include "dqn/epsilon_schedule.h"
#include "dqn/frame_stack.h"
#include "dqn/learner.h"
#include "dqn/replay_buffer.h"
#include "dqn/seeds.h"
#include "sim/lane_env.h"

namespace ra::dqn {
namespace {

// Averages of the updates since the last curve point.
struct UpdateWindow {
  double loss = 0, mean_q = 0, grad_norm = 0;
  int count = 0;
  void Add(const UpdateStats& s) {
    loss += s.loss;
    mean_q += s.mean_q;
    grad_norm += s.grad_norm;
    ++count;
  }
};

constexpr std::int64_t kProgressEvery = 1000;  // steps between progress/cancel checks

Status ValidateEvaluations(const CurveEvaluation& e, std::int64_t steps) {
  if (e.at_steps.empty()) return {};
  if (static_cast<int>(e.at_steps.size()) > kMaxCurveEvaluations) {
    return FieldError("eval_at", "at most " + std::to_string(kMaxCurveEvaluations) +
                                     " evaluation points, got " + std::to_string(e.at_steps.size()));
  }
  for (std::size_t i = 0; i < e.at_steps.size(); ++i) {
    const std::int64_t at = e.at_steps[i];
    if (at < 1 || at > steps) {
      return FieldError("eval_at", "steps must be in [1, " + std::to_string(steps) + "], got " +
                                       std::to_string(at));
    }
    if (i > 0 && at <= e.at_steps[i - 1]) return FieldError("eval_at", "steps must be strictly increasing");
  }
  if (e.plan.tracks < 1) return FieldError("tracks", "must be >= 1");
  if (!IsEvaluationSeedRange(e.plan.seed0, static_cast<std::uint64_t>(e.plan.tracks))) {
    return FieldError("seed0", "evaluation seeds must lie below 2^63 (training tracks use the top bit)");
  }
  return e.plan.env.Validate();
}

}  // namespace

Result<TrainResult> Train(std::shared_ptr<const reward::RewardFn> reward, const DqnConfig& config,
                          const RunControl& control, const CurveEvaluation& evaluations) {
  RA_TRY(config.Validate());
  if (!reward) return MakeError(ErrorKind::kInvalidArgument, "no_reward", "training needs a reward");
  RA_TRY(ValidateEvaluations(evaluations, config.steps));
  const auto start_time = std::chrono::steady_clock::now();

  Rng init_rng(StreamSeed(config.seed, kInitStream));
  Rng explore_rng(StreamSeed(config.seed, kExploreStream));
  Rng replay_rng(StreamSeed(config.seed, kReplayStream));
  Learner learner(config, init_rng);
  const AgentInputShape shape = config.InputShape();
  const int input_size = shape.Size();
  ReplayBuffer replay(config.replay_capacity, input_size);
  ReplayBatch batch;
  batch.Resize(input_size, config.batch_size);
  const LinearSchedule epsilon(config.epsilon_start, config.epsilon_end, config.epsilon_fraction,
                               config.steps);

  TrainResult result;
  result.config = config;
  // Episodes last up to max_steps; reserve for the short ones early in training.
  result.curve.episodes.reserve(static_cast<std::size_t>(std::min<std::int64_t>(config.steps / 20 + 16, 1 << 20)));
  std::uint64_t episode = 0;
  sim::LaneEnv env = sim::LaneEnv::ForSeed(TrainingTrackSeed(config.seed, episode), config.env, reward);
  AgentInput frame_buf;
  auto frame = [&](const sim::Observation& o) {
    return FillAgentInput(o, env.state().delta, config.observe_steering, frame_buf);
  };
  // The agent input before and after the step (with k = 1: the two observations).
  FrameStack obs(shape), next_obs(shape);
  obs.Reset(frame(env.Reset()));
  double episode_return = 0;
  UpdateWindow window;
  std::size_t next_eval = 0;
  double eval_wall = 0;

  for (std::int64_t step = 0; step < config.steps; ++step) {
    const double eps = epsilon(step);

    // act
    int action;
    if (explore_rng.Uniform() < eps) {
      action = static_cast<int>(explore_rng.Below(sim::kNumActions));
    } else {
      action = learner.Greedy(obs.view());
    }

    // step
    const sim::StepResult out = env.Step(action);
    if (!std::isfinite(out.reward)) {
      return MakeError(ErrorKind::kInvalidArgument, "reward_not_finite",
                       "the reward evaluated to " + std::to_string(out.reward) + " at step " +
                           std::to_string(out.vars[reward::Var::kT]) + " of training track " +
                           std::to_string(env.track().seed()));
    }
    next_obs = obs;
    next_obs.Push(frame(out.obs));

    // store: only leaving the lane is terminal; truncation bootstraps from next_obs.
    replay.Add(obs.view(), action, static_cast<float>(out.reward), next_obs.view(), out.terminated);
    episode_return += out.reward;
    if (out.terminated || out.truncated) {
      const sim::EnvState& s = env.state();
      result.curve.episodes.push_back({.step = step + 1,
                                       .seed = env.track().seed(),
                                       .steps = s.terminated ? s.t - 1 : s.t,
                                       .off_track = s.terminated,
                                       .total_reward = episode_return,
                                       .epsilon = eps});
      ++episode;
      episode_return = 0;
      obs.Reset(frame(env.Reset(TrainingTrackSeed(config.seed, episode))));
    } else {
      obs = next_obs;
    }

    // learn
    if (step >= config.learning_starts && step % config.train_every == 0) {
      replay.Sample(replay_rng, batch);
      window.Add(learner.Update(batch));
      if (window.count == config.curve_every) {
        result.curve.updates.push_back({.step = step + 1,
                                        .updates = learner.updates(),
                                        .loss = window.loss / window.count,
                                        .mean_q = window.mean_q / window.count,
                                        .grad_norm = window.grad_norm / window.count,
                                        .epsilon = eps});
        window = {};
      }
    }

    // sync
    if ((step + 1) % config.target_update_every == 0) learner.Sync();

    // curve evaluation: greedy episodes of the network as it is now; training state untouched.
    if (next_eval < evaluations.at_steps.size() && evaluations.at_steps[next_eval] == step + 1) {
      const auto eval_start = std::chrono::steady_clock::now();
      RunControl eval_control;
      eval_control.cancel = control.cancel;
      RA_ASSIGN_OR_RETURN(auto row, Evaluate(std::make_shared<const Mlp>(learner.online()), evaluations.name, reward,
                          evaluations.plan, eval_control));
      result.curve.evaluations.push_back({.step = step + 1, .stats = std::move(row)});
      ++next_eval;
      eval_wall += std::chrono::duration<double>(std::chrono::steady_clock::now() - eval_start).count();
    }

    if ((step + 1) % kProgressEvery == 0) {
      if (control.Cancelled()) return MakeError(ErrorKind::kCancelled, "cancelled", "training cancelled");
      control.Progress(static_cast<double>(step + 1) / static_cast<double>(config.steps));
    }
  }
  control.Progress(1.0);

  result.network = learner.online();
  result.env_steps = config.steps;
  result.updates = learner.updates();
  result.episodes = static_cast<int>(episode);
  result.eval_wall_s = eval_wall;
  result.wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_time).count() - eval_wall;
  result.steps_per_s = result.wall_s > 0 ? static_cast<double>(config.steps) / result.wall_s : 0;
  return result;
}

}  // namespace ra::dqn
