// The search tree at one decision (paper Fig. 12), layered top-down: the root on top,
// one row per depth, children in action order (+0.1, 0, −0.1 rad). A node's size and
// its fill intensity both grow with its visit count; edge width follows the child's
// visits; the chosen action's branch is drawn thick and dashed so it reads without
// colour. Very large trees are pruned to their most visited nodes (said in the subtitle).
#pragma once

#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "common/error.h"

namespace ra::plots {

inline constexpr int kMaxTreeNodesDrawn = 1500;

// `tree` is MctsPolicy::captured_tree(): {"step", "chosen_action", "nodes":[{id, parent,
// action, visits, mean_value, terminal}]}. `caption` names the candidate and seed.
// kInvalidArgument "bad_plot_input" when "nodes" is missing or no root is found.
Result<std::string> TreeSvg(const nlohmann::json& tree, std::string_view caption = "");

// The tree object inside the documents that carry one: the service's tree.json
// ({"candidate", "seed", "tree":{…}}), the CLI's --tree-at file ({"candidates":[{name,
// tree}]}: the one named `candidate`, else the first) or a bare tree. Sets *name to the
// candidate's name when the document says it.
Result<nlohmann::json> SelectTree(const nlohmann::json& doc, std::string_view candidate, std::string* name);

}  // namespace ra::plots
