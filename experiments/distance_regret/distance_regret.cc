#include "experiments/distance_regret/distance_regret.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include <fmt/format.h>

#include "analysis/compare.h"
#include "analysis/distance.h"
#include "analysis/trajectory.h"
#include "baselines/reference_policies.h"
#include "common/cpu_time.h"
#include "common/parallel.h"
#include "mcts/mcts_config.h"
#include "mcts/mcts_policy.h"
#include "sim/lane_env.h"

namespace ra::experiments {
namespace {

using Matrix = std::vector<std::vector<double>>;

// One episode of the planner optimising `reward` on track `seed`, recorded with the
// variables every other reward scores it on (analysis::Record drops the env's reward,
// which the planner needs).
analysis::Trajectory PlannerEpisode(const sim::EnvConfig& env_config, std::uint64_t seed,
                                    const std::shared_ptr<const reward::RewardFn>& reward,
                                    const mcts::MctsConfig& config) {
  sim::LaneEnv env = sim::LaneEnv::ForSeed(seed, env_config, reward);
  env.Reset();
  mcts::MctsPolicy policy(config);
  analysis::Trajectory t;
  t.label = "mcts";
  t.track_seed = seed;
  t.vars.push_back(analysis::ResetVars(env));
  policy.BeginEpisode(env);
  while (!env.done()) {
    const int a = policy.Act(env);
    if (policy.Abandoned()) break;
    const sim::StepResult r = env.Step(a);
    t.actions.push_back(a);
    t.vars.push_back(r.vars);
    t.terminated = r.terminated;
    t.truncated = r.truncated;
  }
  return t;
}

Matrix Symmetric(const Matrix& ordered) {
  Matrix s = ordered;
  for (std::size_t a = 0; a < s.size(); ++a) {
    for (std::size_t b = 0; b < s.size(); ++b) s[a][b] = 0.5 * (ordered[a][b] + ordered[b][a]);
  }
  return s;
}

double Elapsed(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

Status ValidateDistanceRegret(const DistanceRegretArgs& a) {
  if (a.tracks < 1 || a.tracks > 100) return FieldError("tracks", "must be in [1, 100]");
  if (a.iterations < 1 || a.iterations > mcts::kMaxIterations) return FieldError("iterations", "out of range");
  if (a.depth < 1 || a.depth > mcts::kMaxDepth) return FieldError("depth", "out of range");
  if (a.max_steps < 1 || a.max_steps > sim::kMaxStepsCap) return FieldError("max_steps", "out of range");
  if (!(a.gamma > 0 && a.gamma <= 1)) return FieldError("gamma", "must be in (0, 1]");
  if (a.coverage_tracks < 1 || a.transitions < 1) return FieldError("transitions", "must be >= 1");
  if (a.bootstrap < 0) return FieldError("bootstrap", "must be >= 0");
  return {};
}

Matrix NormalisedRegret(const Matrix& j, const std::vector<double>& j_random) {
  const std::size_t n = j.size();
  Matrix r(n, std::vector<double>(n, 0.0));
  for (std::size_t a = 0; a < n; ++a) {
    double hi = j_random[a], lo = j_random[a];
    for (std::size_t x = 0; x < n; ++x) {
      hi = std::max(hi, j[a][x]);
      lo = std::min(lo, j[a][x]);
    }
    // A reward indifferent to every policy here has no regret to lose.
    const double range = hi - lo;
    if (!(range > 1e-12 * std::max(1.0, std::fabs(hi)))) continue;
    for (std::size_t b = 0; b < n; ++b) r[a][b] = (j[a][a] - j[a][b]) / range;
  }
  return r;
}

Result<DistanceRegretStudy> RunDistanceRegret(const DistanceRegretArgs& args,
                                              const std::vector<DistanceRegretInput>& rewards) {
  RA_TRY(ValidateDistanceRegret(args));
  if (rewards.size() < 3) return MakeError(ErrorKind::kInvalidArgument, "too_few_rewards", "need at least 3 rewards");
  const auto t0 = std::chrono::steady_clock::now();
  const double cpu0 = ProcessCpuSeconds();
  std::vector<analysis::Candidate> candidates;
  for (const DistanceRegretInput& in : rewards) {
    RA_ASSIGN_OR_RETURN(auto c, analysis::ParseCandidate(in.name, in.text));
    if (c.shaping) {
      return MakeError(ErrorKind::kInvalidArgument, "shaping_unsupported",
                       in.name + ": a `shaping` line is not seen by the planner");
    }
    candidates.push_back(std::move(c));
  }
  const std::size_t n = candidates.size();
  const auto tracks = static_cast<std::size_t>(args.tracks);
  DistanceRegretStudy study;
  study.args = args;
  for (const auto& c : candidates) study.names.push_back(c.name);

  sim::EnvConfig env;
  env.max_steps = args.max_steps;
  mcts::MctsConfig config;
  config.iterations = args.iterations;
  config.decision_budget = mcts::DecisionBudget::kFixed;  // as its committed results (docs/mcts.md)
  config.depth = args.depth;
  config.gamma = args.gamma;

  // The planners: reward b on track t in slot b * tracks + t (results independent of threads).
  const double cpu_plan0 = ProcessCpuSeconds();
  std::vector<analysis::Trajectory> episodes(n * tracks);
  ParallelFor(episodes.size(), args.threads, [&](std::size_t k) {
    episodes[k] = PlannerEpisode(env, args.seed0 + k % tracks, candidates[k / tracks].base, config);
  });
  study.planner_cpu_s = ProcessCpuSeconds() - cpu_plan0;
  std::vector<analysis::Trajectory> random_episodes;
  for (std::size_t t = 0; t < tracks; ++t) {
    baselines::RandomPolicy random(7);
    random_episodes.push_back(analysis::Record(sim::LaneEnv::ForSeed(args.seed0 + t, env), random,
                                               args.max_steps, "random"));
  }
  study.j.assign(n, std::vector<double>(n, 0.0));
  study.j_random.assign(n, 0.0);
  study.planner_survival.assign(n, 0.0);
  for (std::size_t a = 0; a < n; ++a) {
    for (std::size_t b = 0; b < n; ++b) {
      double sum = 0;
      for (std::size_t t = 0; t < tracks; ++t) sum += analysis::Return(candidates[a], episodes[b * tracks + t], args.gamma);
      study.j[a][b] = sum / static_cast<double>(tracks);
    }
    double sum = 0;
    for (const auto& e : random_episodes) sum += analysis::Return(candidates[a], e, args.gamma);
    study.j_random[a] = sum / static_cast<double>(tracks);
    double steps = 0;
    for (std::size_t t = 0; t < tracks; ++t) steps += episodes[a * tracks + t].survival();
    study.planner_survival[a] = steps / static_cast<double>(tracks);
  }
  study.regret = NormalisedRegret(study.j, study.j_random);
  study.regret_sym = Symmetric(study.regret);
  for (std::size_t a = 0; a < n; ++a) {
    for (std::size_t b = 0; b < n; ++b) study.negative_ordered += (a != b && study.regret[a][b] < 0) ? 1 : 0;
  }

  // The distances: the module's (certificate classes share a vector), the same without
  // the classes, and without canonicalisation.
  const double cpu_dist0 = ProcessCpuSeconds();
  analysis::CompareOptions copt;
  copt.env = env;
  copt.gamma = args.gamma;
  copt.tracks = args.coverage_tracks;
  copt.bank = false;
  copt.distance = false;
  const analysis::CompareReport classes = analysis::CompareCandidates(candidates, copt);
  study.representative = classes.representative;
  std::vector<int> identity(n);
  for (std::size_t i = 0; i < n; ++i) identity[i] = static_cast<int>(i);
  analysis::DistanceOptions dopt;
  dopt.env = env;
  dopt.gamma = args.gamma;
  dopt.tracks = args.coverage_tracks;
  dopt.transitions = args.transitions;
  dopt.bootstrap = 0;
  struct Kind {
    const char* name;
    const char* description;
    const std::vector<int>* rep;
    bool canonicalise;
  };
  const Kind kinds[] = {
      {"dard_starc", "DARD-canonicalised, STARC-normalised, certified classes at distance 0 (the module's distance)",
       &study.representative, true},
      {"dard_starc_no_classes", "DARD-canonicalised, STARC-normalised, without the certificates' classes", &identity,
       true},
      {"raw_starc", "STARC-normalised R(s,a,s') without canonicalisation or classes", &identity, false},
  };
  for (std::size_t i = 0; i < n; ++i) {
    if (study.planner_survival[i] >= 0.9 * args.max_steps) study.survivors.push_back(static_cast<int>(i));
  }
  const auto sub = [&](const Matrix& m) {
    Matrix out;
    for (int i : study.survivors) {
      out.emplace_back();
      for (int j : study.survivors) out.back().push_back(m[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)]);
    }
    return out;
  };
  for (const Kind& k : kinds) {
    dopt.canonicalise = k.canonicalise;
    DistanceKind out;
    out.name = k.name;
    out.description = k.description;
    out.d = analysis::Distances(candidates, *k.rep, dopt).d;
    out.symmetric = CorrelateOverPairs(out.d, study.regret_sym, args.bootstrap, 1);
    out.survivors = CorrelateOverPairs(sub(out.d), sub(study.regret_sym), args.bootstrap, 2);
    study.distances.push_back(std::move(out));
  }
  for (DistanceKind& k : study.distances) {
    k.pearson_minus_raw = Difference(k.symmetric, study.distances.back().symmetric, false);
    k.spearman_minus_raw = Difference(k.symmetric, study.distances.back().symmetric, true);
  }
  study.distance_cpu_s = ProcessCpuSeconds() - cpu_dist0;
  study.total_cpu_s = ProcessCpuSeconds() - cpu0;
  study.wall_s = Elapsed(t0);
  return study;
}

namespace {

nlohmann::json CiJson(const CorrelationCi& c) { return {{"value", c.value}, {"lo", c.lo}, {"hi", c.hi}}; }

}  // namespace

nlohmann::json DistanceRegretJson(const DistanceRegretStudy& s) {
  const DistanceRegretArgs& a = s.args;
  nlohmann::json j;
  j["experiment"] = "distance_regret";
  j["command"] = a.command_line;
  j["config"] = {{"tracks", a.tracks},           {"seed0", a.seed0},
                 {"iterations", a.iterations},   {"depth", a.depth},
                 {"max_steps", a.max_steps},     {"gamma", a.gamma},
                 {"coverage_tracks", a.coverage_tracks}, {"transitions", a.transitions},
                 {"bootstrap", a.bootstrap},     {"bootstrap_unit", "rewards"}};
  j["regret_definition"] =
      "regret(A,B) = (J_A(pi_A) - J_A(pi_B)) / (max_X J_A(pi_X) - min_X J_A(pi_X)), X over every planner and random; "
      "symmetric regret = mean of the two ordered regrets";
  j["names"] = s.names;
  std::vector<std::string> cls;
  for (int r : s.representative) cls.push_back(s.names[static_cast<std::size_t>(r)]);
  j["class"] = cls;
  j["returns"] = s.j;
  j["returns_random"] = s.j_random;
  j["planner_survival"] = s.planner_survival;
  j["regret"] = s.regret;
  j["regret_symmetric"] = s.regret_sym;
  j["negative_ordered_regrets"] = s.negative_ordered;
  std::vector<std::string> surv;
  for (int i : s.survivors) surv.push_back(s.names[static_cast<std::size_t>(i)]);
  j["survivors"] = surv;
  nlohmann::json kinds = nlohmann::json::array();
  for (const DistanceKind& k : s.distances) {
    kinds.push_back({{"name", k.name},
                     {"description", k.description},
                     {"pairs", k.symmetric.pairs},
                     {"pearson", CiJson(k.symmetric.pearson)},
                     {"spearman", CiJson(k.symmetric.spearman)},
                     {"pearson_minus_raw", CiJson(k.pearson_minus_raw)},
                     {"spearman_minus_raw", CiJson(k.spearman_minus_raw)},
                     {"survivors_only",
                      {{"pairs", k.survivors.pairs},
                       {"pearson", CiJson(k.survivors.pearson)},
                       {"spearman", CiJson(k.survivors.spearman)}}},
                     {"distance", k.d}});
  }
  j["distances"] = kinds;
  j["cpu_s"] = {{"planners", s.planner_cpu_s}, {"distances", s.distance_cpu_s}, {"total", s.total_cpu_s}};
  j["wall_s"] = s.wall_s;
  return j;
}

std::string DistanceRegretMarkdown(const DistanceRegretStudy& s) {
  const DistanceRegretArgs& a = s.args;
  const std::size_t n = s.names.size();
  std::string md = "# Distance against regret (issue 26 item 2)\n\n";
  md += fmt::format("`{}`\n\n", a.command_line);
  md += fmt::format(
      "{} rewards, {} unordered pairs. Regret: MCTS ({} iterations, depth {}, gamma {}) optimising B on tracks "
      "{}..{} ({} steps), scored under A; regret(A,B) = (J_A(pi_A) - J_A(pi_B)) / (A's return range over every "
      "planner of the set and random steering), symmetrised as the mean of both orders. Distances on {} "
      "transitions of the coverage of {} tracks. Intervals: 95% percentile bootstrap over rewards ({} resamples; "
      "a resample draws {} rewards with replacement and keeps the pairs of two different rewards).\n\n",
      n, n * (n - 1) / 2, a.iterations, a.depth, a.gamma, a.seed0, a.seed0 + static_cast<std::uint64_t>(a.tracks) - 1,
      a.max_steps, a.transitions, a.coverage_tracks, a.bootstrap, n);
  md += "| distance | Pearson r [95% CI] | Spearman rho [95% CI] |\n| --- | --- | --- |\n";
  for (const DistanceKind& k : s.distances) {
    md += fmt::format("| {} | {:+.3f} [{:+.3f}, {:+.3f}] | {:+.3f} [{:+.3f}, {:+.3f}] |\n", k.name,
                      k.symmetric.pearson.value, k.symmetric.pearson.lo, k.symmetric.pearson.hi,
                      k.symmetric.spearman.value, k.symmetric.spearman.lo, k.symmetric.spearman.hi);
  }
  md += "\n";
  for (const DistanceKind& k : s.distances) md += fmt::format("- `{}`: {}\n", k.name, k.description);
  md += "\nPaired difference against `raw_starc` (same resamples):\n\n"
        "| distance | Pearson minus raw [95% CI] | Spearman minus raw [95% CI] |\n| --- | --- | --- |\n";
  for (const DistanceKind& k : s.distances) {
    if (&k == &s.distances.back()) break;
    md += fmt::format("| {} | {:+.3f} [{:+.3f}, {:+.3f}] | {:+.3f} [{:+.3f}, {:+.3f}] |\n", k.name,
                      k.pearson_minus_raw.value, k.pearson_minus_raw.lo, k.pearson_minus_raw.hi,
                      k.spearman_minus_raw.value, k.spearman_minus_raw.lo, k.spearman_minus_raw.hi);
  }
  md += fmt::format(
      "\nExploratory (subset chosen after seeing the pairs): the {} rewards whose own planner keeps the lane for "
      ">= 90% of max_steps, {} pairs.\n\n| distance | Pearson r [95% CI] | Spearman rho [95% CI] |\n"
      "| --- | --- | --- |\n",
      s.survivors.size(), s.distances.empty() ? 0 : s.distances.front().survivors.pairs);
  for (const DistanceKind& k : s.distances) {
    md += fmt::format("| {} | {:+.3f} [{:+.3f}, {:+.3f}] | {:+.3f} [{:+.3f}, {:+.3f}] |\n", k.name,
                      k.survivors.pearson.value, k.survivors.pearson.lo, k.survivors.pearson.hi,
                      k.survivors.spearman.value, k.survivors.spearman.lo, k.survivors.spearman.hi);
  }
  md += fmt::format(
      "\nOrdered pairs with negative regret (the planner optimising B scored higher under A than the one "
      "optimising A: a small budget is not optimal): {} of {}.\n\n",
      s.negative_ordered, n * (n - 1));
  md += "## Per reward\n\n| reward | class | planner survival, steps | J under own planner | J under random |\n"
        "| --- | --- | --- | --- | --- |\n";
  for (std::size_t i = 0; i < n; ++i) {
    md += fmt::format("| {} | {} | {:.1f} | {:.4g} | {:.4g} |\n", s.names[i],
                      s.names[static_cast<std::size_t>(s.representative[i])], s.planner_survival[i], s.j[i][i],
                      s.j_random[i]);
  }
  md += fmt::format("\nCPU: planners {:.1f} s, distances {:.1f} s, total {:.1f} s; elapsed {:.1f} s.\n",
                    s.planner_cpu_s, s.distance_cpu_s, s.total_cpu_s, s.wall_s);
  return md;
}

}  // namespace ra::experiments
