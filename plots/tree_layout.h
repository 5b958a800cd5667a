// Layered layout of a search tree: depth → row, leaves in depth-first order → columns,
// a parent centred over its children (a simple tidy layout, O(nodes)).
#pragma once

#include <vector>

namespace ra::plots {

struct TreeNode {
  int id = 0;          // index in the tree's node array
  int parent = -1;     // index of the parent, -1 at the root
  int action = -1;     // action from the parent
  int visits = 0;
  double mean_value = 0;
  bool terminal = false;
  // Layout outputs.
  int depth = 0;
  double column = 0;   // horizontal position in leaf units (0 … leaves−1)
  std::vector<int> children;  // indices into the node vector, in action order
};

struct TreeLayout {
  std::vector<TreeNode> nodes;  // only the nodes kept
  int root = -1;                // index into nodes
  int max_depth = 0;
  int leaves = 0;
  int dropped = 0;              // nodes pruned for size
  int min_visits = 0;           // visit threshold of the pruning (0 = none)
};

// Keeps at most `max_nodes` (the most visited; a kept node's ancestors always have at
// least as many visits, so the kept set stays connected) and lays them out. Nodes whose
// parent is unknown are dropped. `root` < 0 in the result when there is none.
TreeLayout LayoutTree(std::vector<TreeNode> nodes, int max_nodes);

}  // namespace ra::plots
