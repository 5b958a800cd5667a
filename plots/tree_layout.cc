#include "plots/tree_layout.h"

#include <algorithm>
#include <functional>
#include <unordered_map>

namespace ra::plots {
namespace {

// Visit threshold that keeps at most `max_nodes` nodes.
int Threshold(const std::vector<TreeNode>& nodes, int max_nodes) {
  if (static_cast<int>(nodes.size()) <= max_nodes) return 0;
  std::vector<int> visits;
  for (const auto& n : nodes) visits.push_back(n.visits);
  std::sort(visits.begin(), visits.end(), std::greater<>());
  // Strictly above the visits of the first node that does not fit.
  return visits[static_cast<std::size_t>(max_nodes)] + 1;
}

}  // namespace

TreeLayout LayoutTree(std::vector<TreeNode> input, int max_nodes) {
  TreeLayout out;
  out.min_visits = Threshold(input, max_nodes);
  std::unordered_map<int, int> index;  // id → position in out.nodes
  for (auto& n : input) {
    if (n.visits < out.min_visits && n.parent >= 0) continue;
    n.children.clear();
    index[n.id] = static_cast<int>(out.nodes.size());
    out.nodes.push_back(std::move(n));
  }
  out.dropped = static_cast<int>(input.size() - out.nodes.size());
  for (int i = 0; i < static_cast<int>(out.nodes.size()); ++i) {
    TreeNode& n = out.nodes[static_cast<std::size_t>(i)];
    if (n.parent < 0) {
      if (out.root < 0) out.root = i;
      continue;
    }
    auto it = index.find(n.parent);
    if (it != index.end() && it->second != i) out.nodes[static_cast<std::size_t>(it->second)].children.push_back(i);
  }
  if (out.root < 0) return out;
  for (auto& n : out.nodes) {
    std::sort(n.children.begin(), n.children.end(), [&](int a, int b) {
      return out.nodes[static_cast<std::size_t>(a)].action < out.nodes[static_cast<std::size_t>(b)].action;
    });
  }
  // Iterative depth-first walk (trees can be deep): leaves take successive columns,
  // parents the middle of their first and last child. Guards against cycles.
  std::vector<char> seen(out.nodes.size(), 0);
  std::vector<std::pair<int, std::size_t>> stack = {{out.root, 0}};
  seen[static_cast<std::size_t>(out.root)] = 1;
  out.nodes[static_cast<std::size_t>(out.root)].depth = 0;
  while (!stack.empty()) {
    auto& [id, next] = stack.back();
    TreeNode& n = out.nodes[static_cast<std::size_t>(id)];
    if (next < n.children.size()) {
      const int c = n.children[next++];
      if (seen[static_cast<std::size_t>(c)]) continue;
      seen[static_cast<std::size_t>(c)] = 1;
      out.nodes[static_cast<std::size_t>(c)].depth = n.depth + 1;
      out.max_depth = std::max(out.max_depth, n.depth + 1);
      stack.push_back({c, 0});
      continue;
    }
    std::vector<int> laid;
    for (int c : n.children) {
      if (out.nodes[static_cast<std::size_t>(c)].depth == n.depth + 1) laid.push_back(c);
    }
    if (laid.empty()) {
      n.column = out.leaves++;
    } else {
      n.column = 0.5 * (out.nodes[static_cast<std::size_t>(laid.front())].column +
                        out.nodes[static_cast<std::size_t>(laid.back())].column);
    }
    stack.pop_back();
  }
  // Unreachable nodes (orphans, cycles) are not drawn.
  for (std::size_t i = 0; i < out.nodes.size(); ++i) {
    if (!seen[i]) out.nodes[i].depth = -1;
  }
  return out;
}

}  // namespace ra::plots
