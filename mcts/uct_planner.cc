#include "mcts/uct_planner.h"

#include <cmath>
#include <vector>

#include "common/check.h"

namespace ra::mcts {

UctPlanner::UctPlanner(const MctsConfig& config, StateMode mode) : config_(config), mode_(mode) {}

void UctPlanner::BeginEpisode(const sim::LaneEnv& env, std::uint64_t rng_seed) {
  work_.emplace(env.Clone());
  rng_ = Rng(rng_seed);
  tree_valid_ = false;
  sim_steps_ = 0;
  have_range_ = false;
}

void UctPlanner::PrepareRoot(const sim::EnvState& state) {
  // The kept subtree's root must be the state the real episode reached; the simulator is
  // deterministic, so anything else means a fresh tree.
  bool same = false;
  if (tree_valid_) {  // an invalid tree may be empty: no root to look at
    const sim::EnvState& root = tree_.root().state;
    same = root.t == state.t && root.x == state.x && root.y == state.y &&
           root.theta == state.theta && root.delta == state.delta;
  }
  if (!same) {
    tree_.Reset(state);
    tree_valid_ = true;
  }
}

void UctPlanner::Search(const sim::LaneEnv& env) {
  RA_CHECK_MSG(work_.has_value(), "BeginEpisode must be called first");
  PrepareRoot(env.state());
  if (config_.budget == BudgetKind::kIterations) {
    for (int k = 0; k < config_.iterations; ++k) Iterate();
  } else {
    const std::int64_t stop = sim_steps_ + config_.sim_steps;
    while (sim_steps_ < stop) Iterate();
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
  tree_valid_ = tree_.Advance(action);
  return action;
}

int UctPlanner::Decide(const sim::LaneEnv& env) {
  Search(env);
  return Commit();
}

double UctPlanner::Normalized(double value) const {
  if (!config_.normalize || !have_range_ || value_max_ <= value_min_) return value;
  return (value - value_min_) / (value_max_ - value_min_);
}

int UctPlanner::SelectChild(const Node& parent) const {
  const double log_n = std::log(static_cast<double>(parent.visits));
  int best = kNoNode;
  double best_score = -INFINITY;
  for (int child_index : parent.children) {
    const Node& child = tree_.node(child_index);
    const double explore =
        2.0 * config_.c * std::sqrt(2.0 * log_n / static_cast<double>(child.visits));
    const double score = Normalized(child.MeanValue()) + explore;
    if (score > best_score) {
      best_score = score;
      best = child_index;
    }
  }
  return best;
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
  return tree_.AddChild(leaf, action, work_->state(), out.reward, out.terminated || out.truncated);
}

double UctPlanner::Rollout() {
  double ret = 0, discount = 1;
  for (int h = 0; h < config_.depth && !work_->done(); ++h) {
    const sim::StepOutcome out =
        work_->Advance(static_cast<int>(rng_.Below(sim::kNumActions)));
    ++sim_steps_;
    ret += discount * out.reward;
    discount *= config_.gamma;
  }
  return ret;
}

void UctPlanner::Backup(int leaf, double leaf_value) {
  double value = leaf_value;
  for (int i = leaf; i != kNoNode; i = tree_.node(i).parent) {
    Node& n = tree_.node(i);
    n.visits += 1;
    n.value_sum += value;
    if (!have_range_) {
      value_min_ = value_max_ = value;
      have_range_ = true;
    } else {
      value_min_ = std::min(value_min_, value);
      value_max_ = std::max(value_max_, value);
    }
    value = n.reward + config_.gamma * value;
  }
}

void UctPlanner::Iterate() {
  // select
  int node = 0;
  while (!tree_.node(node).terminal && tree_.node(node).expanded == sim::kNumActions) {
    node = SelectChild(tree_.node(node));
  }
  if (tree_.node(node).terminal) {
    // The episode ends here: the value is just the transition's reward.
    Backup(node, tree_.node(node).reward);
    return;
  }
  // expand
  const int leaf = Expand(node);
  // rollout (the working env now holds the leaf's state)
  const double future = tree_.node(leaf).terminal ? 0.0 : Rollout();
  // backup
  Backup(leaf, tree_.node(leaf).reward + config_.gamma * future);
}

}  // namespace ra::mcts
