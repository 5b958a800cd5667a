#include "mcts/search_tree.h"

#include <cmath>

#include "common/check.h"

namespace ra::mcts {

void SearchTree::Reset(const sim::EnvState& root_state) {
  nodes_.clear();
  states_.clear();
  nodes_.emplace_back();
  states_.push_back(root_state);
}

int SearchTree::AddChild(int parent, int action, const sim::EnvState& state, double reward,
                         bool terminal) {
  Node& child = nodes_.emplace_back();
  child.parent = parent;
  child.action = action;
  child.reward = reward;
  child.terminal = terminal;
  states_.push_back(state);
  const int index = size() - 1;
  Node& p = node(parent);
  RA_CHECK_EQ(p.children[static_cast<std::size_t>(action)], kNoNode);
  p.children[static_cast<std::size_t>(action)] = index;
  p.expanded += 1;
  return index;
}

bool SearchTree::Backup(int leaf, double leaf_value, double gamma, ValueRange& range, double* root_child_value) {
  double value = leaf_value;
  bool finite = true;
  for (int i = leaf;;) {
    Node& n = node(i);
    n.AddValue(value);
    finite = finite && std::isfinite(n.MeanValue());
    range.Add(value);
    if (n.parent == 0 && root_child_value != nullptr) *root_child_value = value;
    if (n.parent == kNoNode) break;
    i = n.parent;
    value = node(i).reward + gamma * value;
  }
  return finite;
}

bool SearchTree::Advance(int action) {
  const int keep = root().children[static_cast<std::size_t>(action)];
  if (keep == kNoNode) return false;
  // Breadth-first copy of the kept subtree with indices remapped; parents precede
  // children in the copy, so one pass fixes every link.
  scratch_.clear();
  std::vector<int> order{keep};
  std::vector<int> remap(nodes_.size(), kNoNode);
  for (std::size_t head = 0; head < order.size(); ++head) {
    const int old_index = order[head];
    remap[static_cast<std::size_t>(old_index)] = static_cast<int>(head);
    for (int child : node(old_index).children) {
      if (child != kNoNode) order.push_back(child);
    }
  }
  scratch_.reserve(order.size());
  scratch_states_.clear();
  scratch_states_.reserve(order.size());
  for (int old_index : order) {
    scratch_states_.push_back(state(old_index));
    Node n = node(old_index);
    n.parent = old_index == keep ? kNoNode : remap[static_cast<std::size_t>(n.parent)];
    for (int& child : n.children) {
      if (child != kNoNode) child = remap[static_cast<std::size_t>(child)];
    }
    scratch_.push_back(n);
  }
  scratch_.front().action = -1;
  nodes_.swap(scratch_);
  states_.swap(scratch_states_);
  return true;
}

nlohmann::json SearchTree::ToJson() const {
  nlohmann::json out = nlohmann::json::array();
  std::vector<int> depth(nodes_.size(), 0);  // parents precede their children
  for (int i = 0; i < size(); ++i) {
    const Node& n = node(i);
    const sim::EnvState& st = state(i);
    if (n.parent != kNoNode) depth[static_cast<std::size_t>(i)] = depth[static_cast<std::size_t>(n.parent)] + 1;
    out.push_back({{"id", i},
                   {"parent", n.parent},
                   {"depth", depth[static_cast<std::size_t>(i)]},
                   {"action", n.action},
                   {"visits", n.visits},
                   {"mean_value", n.MeanValue()},
                   {"reward", n.reward},
                   {"terminal", n.terminal},
                   {"state",
                    {{"x", st.x},
                     {"y", st.y},
                     {"theta", st.theta},
                     {"delta", st.delta},
                     {"s", st.s},
                     {"d", st.d},
                     {"psi", st.psi},
                     {"t", st.t}}}});
  }
  return out;
}

}  // namespace ra::mcts
