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
  double value_sum = 0;                  // Σ of backed-up discounted returns from this node
  double reward = 0;                     // reward of the transition into this node
  bool terminal = false;                 // the transition ended the episode
  sim::EnvState state;                   // simulator state after the transition (clone)

  double MeanValue() const { return visits > 0 ? value_sum / static_cast<double>(visits) : 0.0; }
};

class SearchTree {
 public:
  // A fresh tree whose root holds `root_state`.
  void Reset(const sim::EnvState& root_state);
  // Keeps only the subtree under the root's child for `action` as the new tree; returns
  // false (tree reset needed) when that child does not exist.
  bool Advance(int action);

  int AddChild(int parent, int action, const sim::EnvState& state, double reward, bool terminal);

  Node& node(int i) { return nodes_[static_cast<std::size_t>(i)]; }
  const Node& node(int i) const { return nodes_[static_cast<std::size_t>(i)]; }
  Node& root() { return nodes_.front(); }
  const Node& root() const { return nodes_.front(); }
  int size() const { return static_cast<int>(nodes_.size()); }

  // Nodes with state, visits, mean value, parent (the data behind the paper's Fig. 12).
  nlohmann::json ToJson() const;

 private:
  std::vector<Node> nodes_;
  std::vector<Node> scratch_;  // reused by Advance's compaction
};

}  // namespace ra::mcts
