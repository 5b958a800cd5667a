#include "learnability/learnability.h"

#include <algorithm>
#include <optional>
#include <string>
#include <vector>

#include "common/cpu_time.h"
#include "common/parallel.h"
#include "common/rng.h"
#include "common/stats.h"
#include "learnability/lookahead.h"
#include "learnability/state_sample.h"
#include "sim/track.h"

namespace ra::learnability {
namespace {

struct StateResult {
  int track = 0;
  std::vector<bool> solved;  // per depth index
  double chance = 0;         // optimal-set size / 3
  double gap = 0;            // ActionGapRatio at k = 1
};

struct TrackResult {
  Result<std::vector<JudgedState>> states = std::vector<JudgedState>{};
  std::int64_t sim_steps = 0;
  double cpu_s = 0;
};

StateResult Judge(const JudgedState& s, int track, sim::LaneEnv& env, const std::vector<int>& depths,
                  const mcts::MctsConfig& mcts, int rollouts, std::int64_t* sim_steps) {
  StateResult r;
  r.track = track;
  int n_opt = 0;
  for (bool o : s.optimal) n_opt += o ? 1 : 0;
  r.chance = n_opt / static_cast<double>(sim::kNumActions);
  for (std::size_t i = 0; i < depths.size(); ++i) {
    env.Restore(s.state);
    const LookaheadParams p{depths[i], rollouts, mcts.depth, mcts.gamma, MixSeed(s.stream, i)};
    const LookaheadResult look = Lookahead(env, p);
    *sim_steps += look.sim_steps;
    r.solved.push_back(s.optimal[static_cast<std::size_t>(look.chosen)]);
    if (depths[i] == 1) r.gap = ActionGapRatio(look);
  }
  return r;
}

// Smallest depth whose pooled solved share reaches the threshold; max_k + 1 if none.
int EffectiveHorizon(const std::vector<const StateResult*>& states, const std::vector<int>& depths,
                     const LearnabilityConfig& c) {
  for (std::size_t i = 0; i < depths.size(); ++i) {
    int solved = 0;
    for (const StateResult* s : states) solved += s->solved[i] ? 1 : 0;
    if (!states.empty() && solved >= c.threshold * static_cast<double>(states.size()) - 1e-9) return depths[i];
  }
  return c.max_k + 1;
}

// Percentile interval of the effective horizon over resampled tracks (seeded).
std::pair<int, int> BootstrapHorizon(const std::vector<StateResult>& all, int tracks,
                                     const std::vector<int>& depths, const LearnabilityConfig& c) {
  std::vector<std::vector<const StateResult*>> by_track(static_cast<std::size_t>(tracks));
  for (const StateResult& s : all) by_track[static_cast<std::size_t>(s.track)].push_back(&s);
  Rng rng(MixSeed(c.seed, 0xB007));
  std::vector<double> horizons;
  for (int b = 0; b < c.bootstrap_resamples; ++b) {
    std::vector<const StateResult*> pooled;
    for (int t = 0; t < tracks; ++t) {
      const auto& pick = by_track[rng.Below(static_cast<std::uint32_t>(tracks))];
      pooled.insert(pooled.end(), pick.begin(), pick.end());
    }
    horizons.push_back(EffectiveHorizon(pooled, depths, c));
  }
  const double lo = Percentile(horizons, 0.025);
  const double hi = Percentile(horizons, 0.975);
  // The horizon takes only the depth values: round the interpolated ends outwards to them.
  auto snap_down = [&](double v) {
    if (v > c.max_k) return c.max_k + 1;
    int k = depths.front();
    for (int d : depths) k = d <= v + 1e-9 ? d : k;
    return k;
  };
  auto snap_up = [&](double v) {
    for (int d : depths) {
      if (d >= v - 1e-9) return d;
    }
    return c.max_k + 1;
  };
  return {snap_down(lo), snap_up(hi)};
}

}  // namespace

Result<Learnability> Measure(std::shared_ptr<const reward::RewardFn> reward, const sim::EnvConfig& env_config,
                             const mcts::MctsConfig& mcts, std::uint64_t seed0, int ranking_tracks,
                             const LearnabilityConfig& config) {
  RA_TRY(config.Validate());
  if (reward == nullptr) return MakeError(ErrorKind::kInvalidArgument, "invalid_argument", "learnability: no reward");
  const int tracks = std::max(1, std::min(config.tracks, ranking_tracks));
  const std::vector<int> depths = config.Depths();
  // The optimal set is what the full-budget planner judges (docs/learnability.md): an
  // adaptive budget would judge from searches cut short where the actions look alike.
  mcts::MctsConfig judge_mcts = mcts;
  judge_mcts.decision_budget = mcts::DecisionBudget::kFixed;

  // Phase 1, per track: sample and judge its states.
  std::vector<TrackResult> per_track(static_cast<std::size_t>(tracks));
  ParallelFor(per_track.size(), config.threads, [&](std::size_t t) {
    const double cpu0 = ThreadCpuSeconds();
    TrackResult& out = per_track[t];
    out.states = SampleTrack(seed0 + t, env_config, judge_mcts, reward, config, &out.sim_steps);
    out.cpu_s = ThreadCpuSeconds() - cpu0;
  });
  std::vector<std::pair<int, const JudgedState*>> work;
  Learnability result;
  for (std::size_t t = 0; t < per_track.size(); ++t) {
    if (!per_track[t].states) return std::unexpected(per_track[t].states.error());
    for (const JudgedState& s : *per_track[t].states) work.emplace_back(static_cast<int>(t), &s);
    result.sim_steps += per_track[t].sim_steps;
    result.cpu_s += per_track[t].cpu_s;
  }

  // Phase 2, per state: the lookahead at every depth, each state on its own stream.
  std::vector<StateResult> judged(work.size());
  std::vector<std::int64_t> steps(work.size(), 0);
  std::vector<double> cpu(work.size(), 0.0);
  ParallelFor(work.size(), config.threads, [&](std::size_t i) {
    const double cpu0 = ThreadCpuSeconds();
    sim::LaneEnv env = sim::LaneEnv::ForSeed(seed0 + static_cast<std::uint64_t>(work[i].first), env_config, reward);
    judged[i] = Judge(*work[i].second, work[i].first, env, depths, mcts, config.rollouts, &steps[i]);
    cpu[i] = ThreadCpuSeconds() - cpu0;
  });

  std::vector<const StateResult*> pooled;
  std::vector<double> gaps;
  for (std::size_t i = 0; i < judged.size(); ++i) {
    pooled.push_back(&judged[i]);
    gaps.push_back(judged[i].gap);
    result.chance_fraction += judged[i].chance;
    result.sim_steps += steps[i];
    result.cpu_s += cpu[i];
  }
  const double n = std::max<double>(1.0, static_cast<double>(judged.size()));
  result.chance_fraction /= n;
  for (std::size_t d = 0; d < depths.size(); ++d) {
    int solved = 0;
    for (const StateResult& s : judged) solved += s.solved[d] ? 1 : 0;
    result.greedy_fraction[depths[d]] = solved / n;
  }
  result.effective_horizon = EffectiveHorizon(pooled, depths, config);
  result.above_max_k = result.effective_horizon > config.max_k;
  std::tie(result.ci95_lo, result.ci95_hi) = BootstrapHorizon(judged, tracks, depths, config);
  result.action_gap = gaps.empty() ? 0.0 : Median(gaps);
  result.states = static_cast<int>(judged.size());
  result.tracks = tracks;
  result.config = config;
  return result;
}

nlohmann::json ToJson(const Learnability& l) {
  nlohmann::json fractions = nlohmann::json::object();
  for (const auto& [k, f] : l.greedy_fraction) fractions[std::to_string(k)] = f;
  return {{"effective_horizon", l.effective_horizon},
          {"effective_horizon_above_max_k", l.above_max_k},
          {"effective_horizon_ci95", {l.ci95_lo, l.ci95_hi}},
          {"greedy_fraction", fractions},
          {"chance_fraction", l.chance_fraction},
          {"action_gap", l.action_gap},
          {"states", l.states},
          {"tracks", l.tracks},
          {"sim_steps", l.sim_steps},
          {"cpu_s", l.cpu_s},
          {"config", ToJson(l.config)}};
}

}  // namespace ra::learnability
