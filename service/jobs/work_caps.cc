#include "service/jobs/work_caps.h"

#include <cmath>

#include <fmt/format.h>

#include "dqn/dqn_config.h"
#include "experiments/ranking_agreement/ladder_study.h"
#include "learnability/learnability_config.h"
#include "mcts/ladder.h"
#include "mcts/rank.h"
#include "service/jobs/job_kind.h"
#include "service/jobs/job_work.h"

namespace ra::service {

std::unexpected<Error> OverLimit(std::string field, std::string message) {
  Error e{ErrorKind::kLimit, "over_limit", std::move(message), {}, std::move(field)};
  return std::unexpected(std::move(e));
}

namespace {

// A physical quantity must lie in [lo, hi] (units in `unit`).
Status InRange(double v, double lo, double hi, const std::string& field, const char* unit) {
  if (std::isfinite(v) && v >= lo && v <= hi) return {};
  return FieldError(field, fmt::format("{} {} is outside the physically sensible range [{}, {}] {}", v, unit, lo,
                                       hi, unit));
}

}  // namespace

double TrackPoints(const sim::EnvConfig& c) { return c.TrackSamples(); }

Status CheckEnvSense(const sim::EnvConfig& env, const std::string& p, const JobLimits& limits) {
  const struct {
    double value, lo, hi;
    const char* name;
    const char* unit;
  } checks[] = {
      {env.speed, 0.1, 100, "speed", "m/s"},
      {env.dt, 1e-3, 1, "dt", "s"},
      {env.lf, 0.1, 10, "lf", "m"},
      {env.lr, 0.1, 10, "lr", "m"},
      {env.lane_half_width, 0.1, 50, "lane_half_width", "m"},
      {env.lookahead, 0.1, 100, "lookahead", "m"},
      {env.sample_spacing, 0.01, 5, "sample_spacing", "m"},
      {env.segment_min, 0.1, 10000, "segment_min", "m"},
      {env.segment_max, 0.1, 10000, "segment_max", "m"},
      {env.ramp, 0.1, 10000, "ramp", "m"},
  };
  for (const auto& c : checks) {
    if (auto s = InRange(c.value, c.lo, c.hi, p + "." + c.name, c.unit); !s) return s;
  }
  const double points = TrackPoints(env);
  if (points > static_cast<double>(limits.max_track_points)) {
    return OverLimit(p + ".sample_spacing",
                     fmt::format("a track of {} needs {:.3g} centerline samples ({:.3g} m of track every {} m), over "
                                 "this server's cap of {} samples (--max-track-points); raise {}.sample_spacing or "
                                 "lower {}.max_steps or {}.speed",
                                 p, points, points * env.sample_spacing, env.sample_spacing,
                                 limits.max_track_points, p, p, p));
  }
  return {};
}

double RankSimSteps(const mcts::RankConfig& rank, int candidates) {
  // Per decision: K iterations of a descent plus a rollout to the horizon H (≤ H steps
  // together), or the simulator-step budget itself; one decision per episode step.
  const double per_decision = rank.mcts.budget == mcts::BudgetKind::kSimSteps
                                  ? static_cast<double>(rank.mcts.sim_steps)
                                  : static_cast<double>(rank.mcts.iterations) * (rank.mcts.depth + 1);
  const double per_episode = static_cast<double>(rank.env.max_steps) * (per_decision + 1);
  return static_cast<double>(candidates) * rank.tracks * per_episode;
}

namespace {

// The rank config one ladder level runs (mcts/ladder.h sweeps exactly this field).
mcts::RankConfig AtLevel(const mcts::RankConfig& rank, double level) {
  mcts::RankConfig c = rank;
  switch (rank.ladder->axis) {
    case mcts::LadderAxis::kSpeed: c.env.speed = level; break;
    case mcts::LadderAxis::kIterations: c.mcts.iterations = static_cast<int>(level); break;
    case mcts::LadderAxis::kLaneHalfWidth: c.env.lane_half_width = level; break;
  }
  return c;
}

}  // namespace

Status CheckRankWork(const mcts::RankConfig& rank, int candidates, const JobLimits& limits, double repeats,
                     const std::string& repeats_field, double learnability_steps) {
  if (auto s = CheckEnvSense(rank.env, "env", limits); !s) return s;
  double steps = 0;
  if (rank.ladder) {
    // A ladder ranks on every level: each level's environment must make sense too.
    for (double level : rank.ladder->levels) {
      const mcts::RankConfig c = AtLevel(rank, level);
      if (auto s = CheckEnvSense(c.env, "env (ladder level " + fmt::format("{}", level) + ")", limits); !s) return s;
      steps += RankSimSteps(c, candidates);
    }
  } else {
    steps = RankSimSteps(rank, candidates);
  }
  steps = steps * repeats + learnability_steps;
  if (steps <= limits.max_sim_steps) return {};
  const std::string budget = rank.mcts.budget == mcts::BudgetKind::kSimSteps
                                 ? fmt::format("{} mcts.sim_steps", rank.mcts.sim_steps)
                                 : fmt::format("{} mcts.iterations × {} mcts.depth", rank.mcts.iterations,
                                               rank.mcts.depth);
  std::string extra = repeats_field.empty() ? "" : fmt::format(" × {} {}", repeats, repeats_field);
  if (rank.ladder) extra += fmt::format(", summed over {} ladder.levels", rank.ladder->levels.size());
  if (learnability_steps > 0) extra += fmt::format(", plus {:.3g} measuring learnability", learnability_steps);
  return OverLimit("tracks.count",
                   fmt::format("the job would run about {:.3g} simulator steps ({} rewards × {} tracks.count × {} "
                               "env.max_steps × {}{}), over this server's cap of {:.3g} (--max-sim-steps); lower "
                               "tracks.count, mcts.iterations or env.max_steps",
                               steps, candidates, rank.tracks, rank.env.max_steps, budget, extra,
                               limits.max_sim_steps));
}

double DqnWork(const dqn::DqnConfig& d, int eval_tracks, int eval_max_steps) {
  double weights = 0;
  int in = d.InputShape().Size();  // frame_stack × (10, or 11 with observe_steering)
  for (int h : d.hidden) {
    weights += static_cast<double>(in + 1) * h;
    in = h;
  }
  weights += static_cast<double>(in + 1) * 3;
  const double updates = std::max(0.0, static_cast<double>(d.steps - d.learning_starts)) / std::max(1, d.train_every);
  // An update: forward and backward over the batch for the online net, forward for the
  // target (≈ 4 multiply-adds per weight per sample); acting and evaluation: one forward.
  return updates * d.batch_size * weights * 4 + (static_cast<double>(d.steps) +
                                                 static_cast<double>(eval_tracks) * eval_max_steps) * weights;
}

Status CheckDqnWork(const dqn::DqnConfig& d, int eval_tracks, int eval_max_steps, const JobLimits& limits) {
  if (auto s = CheckEnvSense(d.env, "dqn.env", limits); !s) return s;
  const double work = DqnWork(d, eval_tracks, eval_max_steps);
  if (work > limits.max_train_work) {
    std::string layers;
    for (int h : d.hidden) layers += (layers.empty() ? "" : "-") + std::to_string(h);
    return OverLimit("dqn.steps",
                     fmt::format("training would take about {:.3g} multiply-adds ({} dqn.steps, batch {}, hidden "
                                 "layers {}), over this server's cap of {:.3g} (--max-train-work); lower dqn.steps, "
                                 "dqn.batch_size or dqn.hidden",
                                 work, d.steps, d.batch_size, layers, limits.max_train_work));
  }
  // A transition: two observations of ≤ 11 floats, action, reward, flags (≈ 100 B), per
  // stacked frame.
  const double replay = static_cast<double>(d.replay_capacity) * 100 * d.frame_stack;
  if (replay > static_cast<double>(limits.max_replay_bytes)) {
    return OverLimit("dqn.replay_capacity",
                     fmt::format("a replay buffer of {} transitions takes about {:.3g} bytes, over this server's cap "
                                 "of {} bytes", d.replay_capacity, replay, limits.max_replay_bytes));
  }
  return {};
}

double LadderSimSteps(const mcts::RankConfig& rank, int candidates) {
  double steps = 0;
  for (double level : rank.ladder->levels) steps += RankSimSteps(mcts::LevelConfig(rank, level), candidates);
  return steps;
}

Status CheckStudyWork(const experiments::LadderStudyArgs& a, int rewards, const JobLimits& limits,
                      double learnability_steps) {
  RA_TRY(CapAt(a.tracks, limits.max_tracks, "study.tracks.count"));
  RA_TRY(CapAt(a.iterations, limits.max_iterations, "study.iterations"));
  for (double level : a.budget_ladder.levels) {
    RA_TRY(CapAt(static_cast<int>(level), limits.max_iterations, "study.budget_ladder.levels"));
  }
  RA_TRY(CapAt(a.max_steps, limits.max_episode_steps, "study.max_steps"));
  RA_TRY(CapAt(a.dqn_steps, limits.max_train_steps, "study.dqn_steps"));
  RA_TRY(CapAt(a.dqn_checkpoints.back(), limits.max_train_steps, "study.dqn_checkpoints"));
  double sim_steps = learnability_steps;
  for (mcts::RolloutPolicy r : a.rollouts) {
    for (bool budget : {false, true}) {
      const mcts::RankConfig rank = experiments::StudyRankConfig(a, r, budget);
      for (double level : rank.ladder->levels) {
        RA_TRY(CheckEnvSense(mcts::LevelConfig(rank, level).env, budget ? "study.budget_speed" : "study.speed_ladder",
                             limits));
      }
      sim_steps += LadderSimSteps(rank, rewards);
    }
  }
  if (sim_steps > limits.max_sim_steps) {
    return OverLimit("study.tracks.count",
                     fmt::format("the MCTS ladders would take about {:.3g} simulator steps ({} rewards × {} tracks × "
                                 "{} rollout policies × both ladders{}), over this server's cap of {:.3g} "
                                 "(--max-sim-steps); lower tracks.count, iterations, max_steps or the levels",
                                 sim_steps, rewards, a.tracks, a.rollouts.size(),
                                 learnability_steps > 0 ? ", plus measuring learnability" : "", limits.max_sim_steps));
  }
  RA_ASSIGN_OR_RETURN(auto levels, experiments::StudyDqnLevels(a));
  double work = 0;
  for (const auto& level : levels) {
    if (auto s = CheckDqnWork(level.config, a.tracks, a.max_steps, limits); !s) {
      // One agent over the train job's cap: say which of the study's fields made it.
      Error e = s.error();
      e.field = level.budget < 0 ? "study.dqn_steps" : "study.dqn_checkpoints";
      e.message = "one agent (" + level.label + "): " + e.message;
      return std::unexpected(std::move(e));
    }
    work += DqnWork(level.config, a.tracks, a.max_steps) * rewards * a.train_seeds;
  }
  if (work <= limits.max_study_work) return {};
  return OverLimit("study.train_seeds",
                   fmt::format("the trainings would take about {:.3g} multiply-adds ({} agents: {} rewards × {} "
                               "train_seeds × {} levels), over this server's cap of {:.3g} (--max-study-work); "
                               "lower train_seeds, dqn_steps, dqn_checkpoints or the levels",
                               work, static_cast<std::size_t>(rewards * a.train_seeds) * levels.size(), rewards,
                               a.train_seeds, levels.size(), limits.max_study_work));
}

Status AdmitWork(const JobWork& work, const JobLimits& limits, std::string_view kind) {
  if (work.Empty() && !work.no_simulation) {
    return MakeError(ErrorKind::kInternal, "undeclared_work",
                     "the " + std::string(kind) + " kind declared no work to check against this server's caps");
  }
  for (const JobWork::Env& e : work.envs) RA_TRY(CheckEnvSense(e.env, e.field, limits));
  for (const JobWork::Ranking& r : work.rankings) {
    const mcts::RankConfig& c = r.rank;
    RA_TRY(CapAt(c.tracks, limits.max_tracks, "tracks.count"));
    RA_TRY(CapAt(c.mcts.iterations, limits.max_iterations, "mcts.iterations"));
    RA_TRY(CapAt(c.mcts.depth, limits.max_rollout_depth, "mcts.depth"));
    if (c.ladder && c.ladder->axis == mcts::LadderAxis::kIterations) {
      for (double level : c.ladder->levels) RA_TRY(CapAt(static_cast<int>(level), limits.max_iterations, "ladder.levels"));
    }
    RA_TRY(CapAt(c.env.max_steps, limits.max_episode_steps, "env.max_steps"));
    const double learn = r.learnability ? r.candidates * learnability::LearnabilitySimSteps(
                                                              learnability::LearnabilityConfig{}, c.mcts.iterations,
                                                              c.mcts.depth, c.tracks)
                                        : 0;
    RA_TRY(CheckRankWork(c, r.candidates, limits, r.repeats, r.repeats_field, learn));
  }
  for (const JobWork::Training& t : work.trainings) {
    RA_TRY(CheckDqnWork(t.dqn, t.eval_tracks, t.eval_max_steps, limits));
  }
  for (const auto& check : work.own_checks) RA_TRY(check(limits));
  return {};
}

nlohmann::json LimitsJson(const JobLimits& l) {
  return {{"tracks_count", l.max_tracks},
          {"rewards_per_job", l.max_rewards},
          {"study_rewards_per_job", l.max_study_rewards},
          {"mcts_iterations", l.max_iterations},
          {"mcts_depth", l.max_rollout_depth},
          {"env_max_steps", l.max_episode_steps},
          {"dqn_steps", l.max_train_steps},
          {"tune_budget", l.max_tune_evaluations},
          {"sim_steps_per_job", l.max_sim_steps},
          {"train_work_per_job", l.max_train_work},
          {"study_work_per_job", l.max_study_work},
          {"track_points", l.max_track_points},
          {"replay_bytes", l.max_replay_bytes},
          {"artifact_bytes", l.max_artifact_bytes}};
}

}  // namespace ra::service
