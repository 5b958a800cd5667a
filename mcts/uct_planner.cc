#include "mcts/uct_planner.h"

#include <algorithm>
#include <cmath>

#include "common/check.h"
#include "sim/pure_pursuit.h"

namespace ra::mcts {
namespace {

// How often (in iterations) the search looks at the stop flag: often enough to stop
// within milliseconds at any budget, rarely enough to cost nothing.
constexpr int kStopPollIterations = 64;

bool SameState(const sim::EnvState& a, const sim::EnvState& b) {
  return a.t == b.t && a.x == b.x && a.y == b.y && a.theta == b.theta && a.delta == b.delta;
}

}  // namespace

UctPlanner::UctPlanner(const MctsConfig& config, StateMode mode) : config_(config), mode_(mode) {
  rollout_actions_.reserve(static_cast<std::size_t>(std::max(0, config_.depth)));
  // sqrt(2 ln N) and 1/sqrt(n) by visit count: selection walks the whole path every
  // iteration, and computing a log and three square roots per level was 40 % of a
  // ranking episode (perf). Counts past the table (reuse keeps visits) are computed.
  const std::int64_t per_decision =
      config_.budget == BudgetKind::kIterations ? config_.iterations : config_.sim_steps;
  const auto size = static_cast<std::size_t>(std::min<std::int64_t>(per_decision, kMaxIterations) + 1);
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
  range_ = {};
}

void UctPlanner::PrepareRoot(const sim::EnvState& state) {
  // A kept subtree's root must be the state the real episode reached; the simulator is
  // deterministic, so anything else means a fresh tree.
  const bool keep = config_.reuse && tree_valid_ && SameState(tree_.root().state, state);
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
  std::int64_t used = 0;
  for (int k = 0; used < budget && k < kMaxIterations; ++k) {
    if (k % kStopPollIterations == 0 && k > 0 && stopped()) return;
    const std::int64_t spent = Iterate();
    if (failure_) return;
    used += config_.budget == BudgetKind::kIterations ? 1 : std::max<std::int64_t>(1, spent);
  }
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

double UctPlanner::Normalized(double value) const {
  if (!config_.normalize || range_.empty || range_.max <= range_.min) return value;
  return (value - range_.min) / (range_.max - range_.min);
}

double UctPlanner::Sqrt2Log(std::int64_t n) const {
  return n < static_cast<std::int64_t>(sqrt_2_log_.size()) ? sqrt_2_log_[static_cast<std::size_t>(n)]
                                                           : std::sqrt(2.0 * std::log(static_cast<double>(n)));
}

double UctPlanner::InvSqrt(std::int64_t n) const {
  return n < static_cast<std::int64_t>(inv_sqrt_.size()) ? inv_sqrt_[static_cast<std::size_t>(n)]
                                                         : 1.0 / std::sqrt(static_cast<double>(n));
}

int UctPlanner::SelectChild(const Node& parent) const {
  // 2·c·sqrt(2 ln N / n) = 2·c·sqrt(2 ln N) · 1/sqrt(n)
  const double scale = 2.0 * config_.c * Sqrt2Log(parent.visits);
  int best = kNoNode;
  double best_score = -INFINITY;
  for (int child_index : parent.children) {
    const Node& child = tree_.node(child_index);
    const double score = Normalized(child.MeanValue()) + scale * InvSqrt(child.visits);
    if (score > best_score) {
      best_score = score;
      best = child_index;
    }
  }
  // Values are finite (non-finite rewards stop the search before they are backed up),
  // so some child always scores above -inf.
  RA_CHECK_NE(best, kNoNode);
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

int UctPlanner::Expand(int leaf) {
  const Node& node = tree_.node(leaf);
  int untried[sim::kNumActions];
  int count = 0;
  for (int a = 0; a < sim::kNumActions; ++a) {
    if (node.children[static_cast<std::size_t>(a)] == kNoNode) untried[count++] = a;
  }
  const int action = untried[rng_.Below(static_cast<std::uint32_t>(count))];
  if (mode_ == StateMode::kClonePerNode) {
    work_->Restore(node.state);
  } else {
    // Replay the path's actions from the root (the measured alternative).
    std::vector<int> path;
    for (int i = leaf; tree_.node(i).parent != kNoNode; i = tree_.node(i).parent) {
      path.push_back(tree_.node(i).action);
    }
    work_->Restore(tree_.root().state);
    for (auto it = path.rbegin(); it != path.rend(); ++it) {
      work_->Advance(*it);
      ++sim_steps_;
    }
  }
  const sim::StepOutcome out = work_->Advance(action);
  ++sim_steps_;
  if (!std::isfinite(out.reward)) {
    Fail(tree_.node(leaf).state, action, "reward is not finite");
    return kNoNode;
  }
  return tree_.AddChild(leaf, action, work_->state(), out.reward, out.terminated || out.truncated);
}

int UctPlanner::GreedyAction() {
  // Try each action for one step from the current state; keep the smallest |d| that
  // stays in the lane (hold first, so ties hold). The probes are simulator steps too.
  const sim::EnvState from = work_->state();
  int best = sim::kHoldAction;
  double best_d = INFINITY;
  for (int a : {sim::kHoldAction, 0, 2}) {
    work_->Restore(from);
    const sim::StepOutcome out = work_->Advance(a);
    ++sim_steps_;
    const double d = out.terminated ? INFINITY : std::abs(work_->state().d);
    if (d < best_d) {
      best_d = d;
      best = a;
    }
  }
  work_->Restore(from);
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
      return GreedyAction();
  }
  return sim::kHoldAction;
}

double UctPlanner::Rollout(int steps) {
  // Actions are recorded so a non-finite return can be traced to its transition
  // afterwards, instead of checking (and copying the state) on every step.
  rollout_actions_.clear();
  double ret = 0, discount = 1;
  for (int h = 0; h < steps && !work_->done(); ++h) {
    const int action = RolloutAction();
    rollout_actions_.push_back(action);
    const sim::StepOutcome out = work_->Advance(action);
    ++sim_steps_;
    ret += discount * out.reward;
    discount *= config_.gamma;
  }
  return ret;
}

void UctPlanner::FindRolloutFailure(const sim::EnvState& leaf_state) {
  work_->Restore(leaf_state);
  double ret = 0, discount = 1;
  for (int action : rollout_actions_) {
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
  Fail(tree_.node(n.parent).state, n.action, what);
}

std::int64_t UctPlanner::Iterate() {
  ++iterations_;
  const std::int64_t steps_before = sim_steps_;
  // select
  int node = 0, depth = 0;
  while (!tree_.node(node).terminal && depth < config_.depth &&
         tree_.node(node).expanded == sim::kNumActions) {
    node = SelectChild(tree_.node(node));
    ++depth;
  }
  if (tree_.node(node).terminal || depth >= config_.depth) {
    // The episode ends here, or the horizon does: the value is just the transition's
    // reward. (The root is neither: it is the real, unfinished episode's state.)
    if (!tree_.Backup(node, tree_.node(node).reward, config_.gamma, range_)) FailAt(node, "discounted return overflows");
    return 0;
  }
  // expand
  const int leaf = Expand(node);
  if (leaf == kNoNode) return sim_steps_ - steps_before;
  ++depth;
  // rollout (the working env now holds the leaf's state) to the horizon
  const double future = tree_.node(leaf).terminal ? 0.0 : Rollout(config_.depth - depth);
  if (!std::isfinite(future)) {
    FindRolloutFailure(tree_.node(leaf).state);
    return sim_steps_ - steps_before;
  }
  // backup
  if (!tree_.Backup(leaf, tree_.node(leaf).reward + config_.gamma * future, config_.gamma, range_)) {
    FailAt(leaf, "discounted return overflows");
  }
  return sim_steps_ - steps_before;
}

}  // namespace ra::mcts
