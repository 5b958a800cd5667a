// The UCT search tree: nodes in one vector (indices, not pointers, so the tree can be
// compacted around the chosen child for subtree reuse and copied for export).
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include <nlohmann/json.hpp>

#include "sim/lane_env.h"

namespace ra::mcts {

inline constexpr int kNoNode = -1;

struct Node {
  int parent = kNoNode;                  // index of the parent, kNoNode at the root
  int action = -1;                       // action taken from the parent to reach this node
  std::array<int, sim::kNumActions> children{kNoNode, kNoNode, kNoNode};
  int expanded = 0;                      // number of children created
  std::int64_t visits = 0;               // n: simulations through this node
  // Running mean of the backed-up discounted returns from this node. Kept as a mean, not
  // a sum, so that n equal returns give exactly that return (a sum divided by n need not).
  double value_mean = 0;
  double reward = 0;                     // reward of the transition into this node
  bool terminal = false;                 // the transition ended the episode

  double MeanValue() const { return value_mean; }
  void AddValue(double value) {
    visits += 1;
    value_mean += (value - value_mean) / static_cast<double>(visits);
  }
};

// Running range of backed-up values (the `normalize` option's min/max).
struct ValueRange {
  double min = 0;
  double max = 0;
  bool empty = true;

  void Add(double v) {
    if (empty) {
      min = max = v;
      empty = false;
    } else {
      min = v < min ? v : min;
      max = v > max ? v : max;
    }
  }
};

class SearchTree {
 public:
  // A fresh tree whose root holds `root_state`.
  void Reset(const sim::EnvState& root_state);
  // Keeps only the subtree under the root's child for `action` as the new tree; returns
  // false (tree reset needed) when that child does not exist.
  bool Advance(int action);

  int AddChild(int parent, int action, const sim::EnvState& state, double reward, bool terminal);
  // Room for `nodes` nodes, kept across Reset: searches that stop at different sizes then
  // reuse one allocation.
  void Reserve(int nodes) {
    nodes_.reserve(static_cast<std::size_t>(nodes));
    states_.reserve(static_cast<std::size_t>(nodes));
  }

  // Adds `leaf_value` (the leaf's return: its reward + γ × what follows it, just its
  // reward when it is terminal) to the leaf and walks up: each parent receives its own
  // incoming reward + γ × the value below it. Every backed-up value goes into `range`.
  // Returns false when some node's mean is no longer finite.
  // `root_child_value`, when given, receives the value added to the root's child on the
  // path (the planner's per-decision stop rule reads it).
  bool Backup(int leaf, double leaf_value, double gamma, ValueRange& range, double* root_child_value = nullptr);

  Node& node(int i) { return nodes_[static_cast<std::size_t>(i)]; }
  const Node& node(int i) const { return nodes_[static_cast<std::size_t>(i)]; }
  Node& root() { return nodes_.front(); }
  const Node& root() const { return nodes_.front(); }
  // Node i's simulator state after its transition (the clone per node). Kept apart from
  // the nodes: selection reads only the statistics, and with the state in the node it
  // walked three times the memory (docs/mcts.md, "Branches, caches and inlining").
  const sim::EnvState& state(int i) const { return states_[static_cast<std::size_t>(i)]; }
  int size() const { return static_cast<int>(nodes_.size()); }

  // Nodes with state, visits, mean value, parent (the data behind the paper's Fig. 12).
  nlohmann::json ToJson() const;

 private:
  std::vector<Node> nodes_;
  std::vector<sim::EnvState> states_;  // by node index
  std::vector<Node> scratch_;  // reused by Advance's compaction
  std::vector<sim::EnvState> scratch_states_;
};

}  // namespace ra::mcts
