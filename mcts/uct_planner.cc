#include "mcts/uct_planner.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "common/check.h"
#include "common/stats.h"
#include "sim/pure_pursuit.h"

namespace ra::mcts {
namespace {

// How often (in iterations) the search looks at the stop flag: often enough to stop
// within milliseconds at any budget, rarely enough to cost nothing.
constexpr int kStopPollIterations = 64;
// How often the adaptive per-decision budget checks whether the answer is clear.
constexpr int kClearCheckIterations = 10;
// A stable choice must also lead every rival by this factor in visits.
constexpr std::int64_t kStableLead = 2;

bool SameState(const sim::EnvState& a, const sim::EnvState& b) {
  return a.t == b.t && a.x == b.x && a.y == b.y && a.theta == b.theta && a.delta == b.delta;
}

}  // namespace

UctPlanner::UctPlanner(const MctsConfig& config, StateMode mode)
    : config_(config),
      mode_(mode),
      adaptive_(config.decision_budget == DecisionBudget::kAdaptive && config.budget == BudgetKind::kIterations) {
  rollout_actions_.resize(static_cast<std::size_t>(std::max(1, config_.depth)));
  // Lane 0: the expansion's transition; lanes 1 … H−1: the rollout's (at most H − 1).
  batch_vars_.resize(static_cast<std::size_t>(std::max(1, config_.depth) + 1));
  batch_rewards_.resize(batch_vars_.size());
  // sqrt(2 ln N) and 1/sqrt(n) by visit count: selection walks the whole path every
  // iteration, and computing a log and three square roots per level was 40 % of a
  // ranking episode (perf). Counts past the table (reuse keeps visits) are computed.
  const std::int64_t per_decision =
      config_.budget == BudgetKind::kIterations ? config_.iterations : config_.sim_steps;
  const auto size = static_cast<std::size_t>(std::min<std::int64_t>(per_decision, kMaxIterations) + 1);
  // A fresh tree holds at most K + 1 nodes; sized once, because adaptive decisions stop at
  // different sizes and a growing tree would allocate in later decisions.
  if (config_.budget == BudgetKind::kIterations) tree_.Reserve(static_cast<int>(size));
  if (adaptive_) t_quantile_.assign(size, std::numeric_limits<double>::quiet_NaN());
  sqrt_2_log_.resize(size);
  inv_sqrt_.resize(size);
  for (std::size_t n = 1; n < size; ++n) {
    sqrt_2_log_[n] = std::sqrt(2.0 * std::log(static_cast<double>(n)));
    inv_sqrt_[n] = 1.0 / std::sqrt(static_cast<double>(n));
  }
}

void UctPlanner::BeginEpisode(const sim::LaneEnv& env, std::uint64_t rng_seed) {
  work_.emplace(env.Clone());
  rng_ = Rng(rng_seed);
  tree_valid_ = false;
  failure_.reset();
  sim_steps_ = 0;
  iterations_ = 0;
  decisions_ = 0;
  range_ = {};
}

void UctPlanner::PrepareRoot(const sim::EnvState& state) {
  // A kept subtree's root must be the state the real episode reached; the simulator is
  // deterministic, so anything else means a fresh tree.
  const bool keep = config_.reuse && tree_valid_ && SameState(tree_.state(0), state);
  if (!keep) {
    tree_.Reset(state);
    tree_valid_ = true;
    range_ = {};  // the value range is the tree's own
  }
}

void UctPlanner::Search(const sim::LaneEnv& env) {
  RA_CHECK_MSG(work_.has_value(), "BeginEpisode must be called first");
  decision_step_ = env.state().t;
  PrepareRoot(env.state());
  if (failure_ || stopped()) return;
  // Both budgets end: an iteration that simulates nothing (it reached a terminal or a
  // horizon leaf) still uses one unit of a sim_steps budget, and no search runs more
  // than kMaxIterations iterations.
  const std::int64_t budget =
      config_.budget == BudgetKind::kIterations ? config_.iterations : config_.sim_steps;
  ++decisions_;
  root_stats_ = {};
  last_clear_best_ = -1;
  tracked_best_ = -1;
  best_since_ = 0;
  std::int64_t used = 0;
  for (int k = 0; used < budget && k < kMaxIterations; ++k) {
    if (k % kStopPollIterations == 0 && k > 0 && stopped()) return;
    const std::int64_t spent = Iterate();
    if (failure_) return;
    used += config_.budget == BudgetKind::kIterations ? 1 : std::max<std::int64_t>(1, spent);
    if (adaptive_) {
      // Stability is counted from the first iteration after which every root child exists.
      const int best = tree_.root().expanded == sim::kNumActions ? BestAction() : -1;
      if (best != tracked_best_) {
        tracked_best_ = best;
        best_since_ = used;
      }
    }
    if (adaptive_ && used < budget && used >= config_.min_iterations && used % kClearCheckIterations == 0 &&
        AnswerIsClear(used, budget)) {
      return;
    }
  }
}

void UctPlanner::RecordRootValue(int action, double value) {
  RootStats& r = root_stats_[static_cast<std::size_t>(action)];
  r.n += 1;
  const double delta = value - r.mean;
  r.mean += delta / static_cast<double>(r.n);
  r.m2 += delta * (value - r.mean);
}

UctPlanner::RootValue UctPlanner::RootValueOf(int action) const {
  const RootStats& r = root_stats_[static_cast<std::size_t>(action)];
  const double se = r.n < 2 ? 0.0 : std::sqrt(r.m2 / static_cast<double>((r.n - 1) * r.n));
  return {r.n, r.mean, se};
}

double UctPlanner::TQuantile(double alpha, int df) {
  // TUpperQuantile bisects for its normal quantile (80 erfc calls, microseconds): the stop
  // rule asks at every check, which cost more CPU than the iterations it saved (measured,
  // issue 24). One alpha per planner; df < K + 1, the table's size, so nothing allocates.
  double& q = t_quantile_[static_cast<std::size_t>(df)];
  if (std::isnan(q)) q = TUpperQuantile(alpha, df);
  return q;
}

bool UctPlanner::AnswerIsClear(std::int64_t done, std::int64_t budget) {
  const Node& root = tree_.root();
  const int best = BestAction();
  const int best_child = root.children[static_cast<std::size_t>(best)];
  if (best_child == kNoNode) return false;
  // 1. No rival can reach the best's visits in the iterations left: K would play it too.
  std::int64_t rival_visits = 0;
  for (int a = 0; a < sim::kNumActions; ++a) {
    const int c = root.children[static_cast<std::size_t>(a)];
    if (a != best && c != kNoNode) rival_visits = std::max(rival_visits, tree_.node(c).visits);
  }
  if (tree_.node(best_child).visits - rival_visits > budget - done) return true;
  // 2. The same most visited action for the last stable_iterations iterations, with at
  //    least twice the visits of any rival. (Stability alone stops too early where the
  //    actions' values are flat, e.g. paper_r1 at 50 m/s: measured in docs/mcts.md.)
  if (best == tracked_best_ && done - best_since_ >= config_.stable_iterations &&
      tree_.node(best_child).visits >= kStableLead * rival_visits) {
    return true;
  }
  // The same action at two checks in a row, then per rival a one-sided Welch bound at the
  // stated confidence (Bonferroni over the two rivals, Student-t with the smaller
  // sample's degrees of freedom) on the difference of mean returns:
  // 3. separated: the played action's mean exceeds every rival's;
  // 4. indifferent: no rival's mean exceeds it by `indifference` of the tree's value
  //    range. Where the actions' values are flat (most decisions at 10 m/s) rule 3 never
  //    fires and K was spent on a choice that hardly matters (docs/mcts.md).
  const bool stable = best == last_clear_best_;
  last_clear_best_ = best;
  if (!stable) return false;
  const RootStats& b = root_stats_[static_cast<std::size_t>(best)];
  if (b.n < 2) return false;
  const double alpha = (1.0 - config_.stop_confidence) / (sim::kNumActions - 1);
  const double tolerance = config_.indifference * (range_.empty ? 0.0 : range_.max - range_.min);
  bool separated = true;
  bool indifferent = config_.indifference > 0;
  for (int a = 0; a < sim::kNumActions; ++a) {
    if (a == best) continue;
    const RootStats& r = root_stats_[static_cast<std::size_t>(a)];
    if (r.n < 2) return false;
    const double se2 = b.m2 / static_cast<double>((b.n - 1) * b.n) + r.m2 / static_cast<double>((r.n - 1) * r.n);
    const double diff = b.mean - r.mean;
    const int df = static_cast<int>(std::min(b.n, r.n) - 1);
    const double bound = se2 <= 0 ? 0.0 : TQuantile(alpha, df) * std::sqrt(se2);
    if (!(diff > bound)) separated = false;
    if (!(bound - diff <= tolerance)) indifferent = false;  // <=: a flat tree (range 0) is indifferent
  }
  return separated || indifferent;
}

int UctPlanner::BestAction() const {
  const Node& root = tree_.root();
  int best = sim::kHoldAction;
  std::int64_t best_visits = -1;
  double best_mean = 0;
  for (int a = 0; a < sim::kNumActions; ++a) {
    const int c = root.children[static_cast<std::size_t>(a)];
    if (c == kNoNode) continue;
    const Node& child = tree_.node(c);
    if (child.visits > best_visits ||
        (child.visits == best_visits && child.MeanValue() > best_mean)) {
      best = a;
      best_visits = child.visits;
      best_mean = child.MeanValue();
    }
  }
  return best;
}

int UctPlanner::Commit() {
  const int action = BestAction();
  tree_valid_ = config_.reuse && tree_.Advance(action);
  return action;
}

int UctPlanner::Decide(const sim::LaneEnv& env) {
  Search(env);
  return Commit();
}

double UctPlanner::Sqrt2Log(std::int64_t n) const {
  return n < static_cast<std::int64_t>(sqrt_2_log_.size()) ? sqrt_2_log_[static_cast<std::size_t>(n)]
                                                           : std::sqrt(2.0 * std::log(static_cast<double>(n)));
}

double UctPlanner::InvSqrt(std::int64_t n) const {
  return n < static_cast<std::int64_t>(inv_sqrt_.size()) ? inv_sqrt_[static_cast<std::size_t>(n)]
                                                         : 1.0 / std::sqrt(static_cast<double>(n));
}

UctPlanner::Normalization UctPlanner::CurrentNormalization() const {
  // `normalize` maps a mean to (mean − min) / (max − min) of the tree's values, as one
  // multiplication per child (the division per child and level was a third of selection);
  // the range only changes in a backup, so an iteration's descent computes it once.
  if (config_.normalize && !range_.empty && range_.max > range_.min) {
    return {range_.min, 1.0 / (range_.max - range_.min)};
  }
  return {0.0, 1.0};
}

int UctPlanner::SelectChild(const Node& parent, const Normalization& norm) const {
  // 2·c·sqrt(2 ln N / n) = 2·c·sqrt(2 ln N) · 1/sqrt(n)
  const double scale = 2.0 * config_.c * Sqrt2Log(parent.visits);
  const double low = norm.low, inv_width = norm.inv_width;
  auto score = [&](int child_index) {
    const Node& child = tree_.node(child_index);
    return (child.MeanValue() - low) * inv_width + scale * InvSqrt(child.visits);
  };
  // The first child with the highest score, chosen by masks rather than branches: which
  // child wins is the search's own coin toss, and the mispredicted branches cost more
  // than the scores (docs/mcts.md, "Branches, caches and inlining").
  static_assert(sim::kNumActions == 3);
  const int c0 = parent.children[0], c1 = parent.children[1], c2 = parent.children[2];
  const double s0 = score(c0), s1 = score(c1), s2 = score(c2);
  const int take1 = -static_cast<int>(s1 > s0);
  const double s01 = s1 > s0 ? s1 : s0;
  const int best01 = c0 ^ ((c0 ^ c1) & take1);
  const int take2 = -static_cast<int>(s2 > s01);
  const int best = best01 ^ ((best01 ^ c2) & take2);
  // Values are finite (non-finite rewards stop the search before they are backed up),
  // so the scores are too.
  RA_CHECK(std::isfinite(s01) && std::isfinite(s2));
  return best;
}

void UctPlanner::Fail(const sim::EnvState& before, int action, const char* what) {
  // Re-simulate the transition with the observation path to get the reward's inputs.
  work_->Restore(before);
  const sim::StepResult step = work_->Step(action);
  NonFiniteReward f;
  f.decision_step = decision_step_;
  f.step = work_->state().t;
  f.reward = step.reward;
  f.vars = step.vars;
  f.what = std::isfinite(step.reward) ? what
           : std::isnan(step.reward)  ? "reward is nan"
           : step.reward > 0          ? "reward is +inf"
                                      : "reward is -inf";
  failure_ = std::move(f);
}

int UctPlanner::ExpandAction(int leaf) {
  const Node& node = tree_.node(leaf);
  // The untried actions in order, gathered without a branch per action (which actions a
  // node lacks is as random as the search, and the branches were mispredicted).
  int untried[sim::kNumActions];
  int count = 0;
  for (int a = 0; a < sim::kNumActions; ++a) {
    untried[count] = a;
    count += node.children[static_cast<std::size_t>(a)] == kNoNode ? 1 : 0;
  }
  const int action = untried[rng_.Below(static_cast<std::uint32_t>(count))];
  if (mode_ == StateMode::kClonePerNode) {
    work_->Restore(tree_.state(leaf));
  } else {
    // Replay the path's actions from the root (the measured alternative).
    std::vector<int> path;
    for (int i = leaf; tree_.node(i).parent != kNoNode; i = tree_.node(i).parent) {
      path.push_back(tree_.node(i).action);
    }
    work_->Restore(tree_.state(0));
    for (auto it = path.rbegin(); it != path.rend(); ++it) {
      work_->Advance(*it);
      ++sim_steps_;
    }
  }
  return action;
}

int UctPlanner::GreedyAction(reward::StepVars& vars) {
  // Try each action for one step from the current state; keep the smallest |d| that
  // stays in the lane (hold first, so ties hold). The probes are simulator steps too; the
  // chosen probe is the step itself (its state and the reward's inputs are kept), so a
  // greedy rollout step costs three transitions, and no reward is evaluated for a probe.
  const sim::EnvState from = work_->state();
  int best = sim::kHoldAction;
  double best_d = INFINITY;
  for (int a : {sim::kHoldAction, 0, 2}) {
    work_->Restore(from);
    const sim::StepOutcome out = work_->Transit(a, &probe_vars_[static_cast<std::size_t>(a)]);
    probe_states_[static_cast<std::size_t>(a)] = work_->state();
    ++sim_steps_;
    const double d = out.terminated ? INFINITY : std::abs(work_->state().d);
    if (d < best_d) {
      best_d = d;
      best = a;
    }
  }
  work_->Restore(probe_states_[static_cast<std::size_t>(best)]);
  vars = probe_vars_[static_cast<std::size_t>(best)];
  return best;
}

int UctPlanner::RolloutAction() {
  switch (config_.rollout) {
    case RolloutPolicy::kRandom:
      return static_cast<int>(rng_.Below(sim::kNumActions));
    case RolloutPolicy::kHold:
      return sim::kHoldAction;
    case RolloutPolicy::kPurePursuit:
      return sim::PurePursuitAction(*work_);
    case RolloutPolicy::kGreedy:
      break;  // stepped by GreedyAction
  }
  return sim::kHoldAction;
}

int UctPlanner::Rollout(int steps) {
  // The transitions are simulated first and their rewards evaluated afterwards, over the
  // whole rollout at once (no rollout policy reads the reward). Actions are recorded so a
  // non-finite return can be traced to its transition afterwards, instead of checking
  // (and copying the state) on every step. Returns the steps simulated.
  if (config_.rollout == RolloutPolicy::kRandom) {
    const int h = work_->TransitRandom(rng_, steps, &batch_vars_[1], rollout_actions_.data());
    rollout_count_ = h;
    sim_steps_ += h;
    return h;
  }
  rollout_count_ = 0;
  int h = 0;
  for (; h < steps && !work_->done(); ++h) {
    reward::StepVars& vars = batch_vars_[static_cast<std::size_t>(1 + h)];
    int action;
    if (config_.rollout == RolloutPolicy::kGreedy) {
      action = GreedyAction(vars);
    } else {
      action = RolloutAction();
      work_->Transit(action, &vars);
      ++sim_steps_;
    }
    rollout_actions_[static_cast<std::size_t>(h)] = action;
    rollout_count_ = h + 1;
  }
  return h;
}

double UctPlanner::DiscountedReturn(int first, int count) const {
  double ret = 0, discount = 1;
  for (int h = 0; h < count; ++h) {
    ret += discount * batch_rewards_[static_cast<std::size_t>(first + h)];
    discount *= config_.gamma;
  }
  return ret;
}

void UctPlanner::FindRolloutFailure(const sim::EnvState& leaf_state) {
  work_->Restore(leaf_state);
  double ret = 0, discount = 1;
  for (int i = 0; i < rollout_count_; ++i) {
    const int action = rollout_actions_[static_cast<std::size_t>(i)];
    const sim::EnvState before = work_->state();
    const sim::StepOutcome out = work_->Advance(action);
    ret += discount * out.reward;
    discount *= config_.gamma;
    if (!std::isfinite(out.reward) || !std::isfinite(ret)) {
      Fail(before, action, "discounted return overflows");
      return;
    }
  }
  RA_CHECK_MSG(false, "a non-finite rollout return must come from one of its transitions");
}

void UctPlanner::FailAt(int node, const char* what) {
  const Node& n = tree_.node(node);
  RA_CHECK_NE(n.parent, kNoNode);
  Fail(tree_.state(n.parent), n.action, what);
}

std::int64_t UctPlanner::Iterate() {
  ++iterations_;
  const std::int64_t steps_before = sim_steps_;
  // select
  int node = 0, depth = 0;
  int root_action = -1;  // the root's child on this iteration's path
  const Normalization norm = CurrentNormalization();
  while (!tree_.node(node).terminal && depth < config_.depth &&
         tree_.node(node).expanded == sim::kNumActions) {
    node = SelectChild(tree_.node(node), norm);
    if (depth == 0) root_action = tree_.node(node).action;
    ++depth;
  }
  if (tree_.node(node).terminal || depth >= config_.depth) {
    // The episode ends here, or the horizon does: the value is just the transition's
    // reward. (The root is neither: it is the real, unfinished episode's state.)
    double root_value = 0;
    if (!tree_.Backup(node, tree_.node(node).reward, config_.gamma, range_, &root_value)) {
      FailAt(node, "discounted return overflows");
    }
    RecordRootValue(root_action, root_value);
    return 0;
  }
  // expand: the new child's transition is lane 0 of the batch, the rollout's the rest
  const int action = ExpandAction(node);
  const sim::StepOutcome out = work_->Transit(action, &batch_vars_[0]);
  ++sim_steps_;
  const bool terminal = out.terminated || out.truncated;
  const sim::EnvState leaf_state = work_->state();
  ++depth;
  // rollout (the working env now holds the leaf's state) to the horizon
  const std::int64_t steps_before_rollout = sim_steps_;
  const int rolled = terminal ? 0 : Rollout(config_.depth - depth);
  const reward::RewardFn* reward = work_->reward();
  if (reward != nullptr) {
    reward->EvaluateBatch(batch_vars_.data(), 1 + rolled, batch_rewards_.data());
  } else {
    std::fill_n(batch_rewards_.begin(), 1 + rolled, 0.0);
  }
  const double leaf_reward = batch_rewards_[0];
  if (!std::isfinite(leaf_reward)) {
    // The search would have stopped before this rollout: its steps are not counted.
    sim_steps_ = steps_before_rollout;
    Fail(tree_.state(node), action, "reward is not finite");
    return sim_steps_ - steps_before;
  }
  const int leaf = tree_.AddChild(node, action, leaf_state, leaf_reward, terminal);
  const double future = terminal ? 0.0 : DiscountedReturn(1, rolled);
  if (!std::isfinite(future)) {
    FindRolloutFailure(leaf_state);
    return sim_steps_ - steps_before;
  }
  // backup
  double root_value = 0;
  if (!tree_.Backup(leaf, leaf_reward + config_.gamma * future, config_.gamma, range_, &root_value)) {
    FailAt(leaf, "discounted return overflows");
  }
  RecordRootValue(root_action < 0 ? action : root_action, root_value);
  return sim_steps_ - steps_before;
}

}  // namespace ra::mcts
