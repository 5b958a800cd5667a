#include "plots/tree_svg.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include <fmt/format.h>

#include "plots/axes.h"
#include "plots/json_access.h"
#include "plots/legend.h"
#include "plots/svg_writer.h"
#include "plots/tree_layout.h"

namespace ra::plots {
namespace {

constexpr double kWidth = 800, kHeight = 500;
constexpr const char* kNodeColor = "#0072B2";
constexpr const char* kChosenColor = "#D55E00";

std::vector<TreeNode> ReadNodes(const nlohmann::json& nodes) {
  std::vector<TreeNode> out;
  for (const auto& j : nodes) {
    TreeNode n;
    n.id = static_cast<int>(NumberOr(j, "id", static_cast<double>(out.size())));
    n.parent = static_cast<int>(NumberOr(j, "parent", -1));
    n.action = static_cast<int>(NumberOr(j, "action", -1));
    n.visits = std::max(0, static_cast<int>(NumberOr(j, "visits", 0)));
    n.mean_value = NumberOr(j, "mean_value", 0);
    n.terminal = BoolOr(j, "terminal");
    out.push_back(n);
  }
  return out;
}

std::string ActionLabel(int action) {
  switch (action) {
    case 0: return "+0.1";
    case 1: return "0";
    case 2: return "\xE2\x88\x92" "0.1";
    default: return "?";
  }
}

// Marks the chosen branch: the root's child with `chosen_action`, then each node's most
// visited child.
std::vector<char> ChosenPath(const TreeLayout& t, int chosen_action) {
  std::vector<char> on(t.nodes.size(), 0);
  int cur = t.root;
  on[static_cast<std::size_t>(cur)] = 1;
  bool first = true;
  while (true) {
    const TreeNode& n = t.nodes[static_cast<std::size_t>(cur)];
    int best = -1;
    for (int c : n.children) {
      const TreeNode& cn = t.nodes[static_cast<std::size_t>(c)];
      if (cn.depth != n.depth + 1) continue;
      if (first && chosen_action >= 0) {
        if (cn.action == chosen_action) best = c;
      } else if (best < 0 || cn.visits > t.nodes[static_cast<std::size_t>(best)].visits) {
        best = c;
      }
    }
    first = false;
    if (best < 0) break;
    on[static_cast<std::size_t>(best)] = 1;
    cur = best;
  }
  return on;
}

}  // namespace

Result<nlohmann::json> SelectTree(const nlohmann::json& doc, std::string_view candidate, std::string* name) {
  if (doc.is_object() && doc.contains("nodes")) return doc;
  if (doc.is_object() && doc.contains("tree")) {
    if (name != nullptr) *name = StringOr(doc, "candidate", "");
    return doc["tree"];
  }
  const nlohmann::json& list = ArrayOr(doc, "candidates");
  for (const auto& c : list) {
    if (!candidate.empty() && StringOr(c, "name") != candidate) continue;
    if (!c.is_object() || !c.contains("tree") || c["tree"].is_null()) continue;
    if (name != nullptr) *name = StringOr(c, "name");
    return c["tree"];
  }
  return MakeError(ErrorKind::kNotFound, "no_tree",
                   candidate.empty() ? "the document holds no search tree"
                                     : "no search tree for candidate \"" + std::string(candidate) + "\"");
}

Result<std::string> TreeSvg(const nlohmann::json& tree, std::string_view caption) {
  if (!tree.is_object() || !tree.contains("nodes") || !tree["nodes"].is_array()) {
    return MakeError(ErrorKind::kInvalidArgument, "bad_plot_input", "tree plot: no \"nodes\" array");
  }
  const int total = static_cast<int>(tree["nodes"].size());
  TreeLayout t = LayoutTree(ReadNodes(tree["nodes"]), kMaxTreeNodesDrawn);
  if (t.root < 0) return MakeError(ErrorKind::kInvalidArgument, "bad_plot_input", "tree plot: no root node");
  const TreeNode& root = t.nodes[static_cast<std::size_t>(t.root)];
  const int chosen = static_cast<int>(NumberOr(tree, "chosen_action", -1));
  std::string subtitle = fmt::format("decision at step {} · {} nodes · root visits {} · chosen action {} rad",
                                     ScalarText(tree, "step"), total, root.visits, ActionLabel(chosen));
  if (t.dropped > 0) subtitle += fmt::format(" · {} shown (visits ≥ {})", total - t.dropped, t.min_visits);
  const std::string title = caption.empty() ? std::string("Search tree") : "Search tree: " + std::string(caption);
  SvgWriter svg(kWidth, kHeight, title, subtitle);
  DrawTitle(svg, title, subtitle);

  const Rect area{30, 70, 560, 390};
  const double dx = t.leaves > 1 ? area.w / (t.leaves - 1) : 0;
  const double dy = t.max_depth > 0 ? area.h / t.max_depth : 0;
  auto px = [&](const TreeNode& n) { return t.leaves > 1 ? area.x + n.column * dx : area.x + area.w / 2; };
  auto py = [&](const TreeNode& n) { return area.y + n.depth * dy; };
  const double max_visits = std::max(1, root.visits);
  const double r_max = std::clamp(dy * 0.25, 4.0, 12.0);  // big nodes are few: overlap is rare
  auto radius = [&](int v) { return 1.2 + (r_max - 1.2) * std::sqrt(v / max_visits); };
  const std::vector<char> chosen_path = ChosenPath(t, chosen);

  svg.Open("g", {{"class", "edges"}});
  for (const TreeNode& parent : t.nodes) {
    if (parent.depth < 0) continue;
    for (int c : parent.children) {
      const TreeNode& n = t.nodes[static_cast<std::size_t>(c)];
      if (n.depth != parent.depth + 1) continue;
      const bool on = chosen_path[static_cast<std::size_t>(c)] != 0;
      Attrs a = {{"x1", Num(px(parent))}, {"y1", Num(py(parent))}, {"x2", Num(px(n))}, {"y2", Num(py(n))},
                 {"stroke", on ? kChosenColor : "#8aa4bd"},
                 {"stroke-width", Num(on ? 3.0 : 0.5 + 2.5 * std::sqrt(n.visits / max_visits))}};
      if (on) a.push_back({"stroke-dasharray", "7 3"});
      svg.Empty("line", a);
      if (parent.depth == 0) {
        svg.Label((px(parent) + px(n)) / 2 + 6, (py(parent) + py(n)) / 2, ActionLabel(n.action), "start",
                  "action-label");
      }
    }
  }
  svg.Close();
  svg.Open("g", {{"class", "series nodes"}, {"data-series", "nodes"}});
  for (std::size_t i = 0; i < t.nodes.size(); ++i) {
    const TreeNode& n = t.nodes[i];
    if (n.depth < 0) continue;
    const double intensity = 0.15 + 0.85 * std::sqrt(n.visits / max_visits);
    svg.Open("g", {{"class", "node"}});
    svg.Element("title", {}, fmt::format("depth {} · action {} · visits {} · mean value {:.3f}{}", n.depth,
                                         ActionLabel(n.action), n.visits, n.mean_value,
                                         n.terminal ? " · terminal (left the lane)" : ""));
    svg.Empty("circle", {{"cx", Num(px(n))}, {"cy", Num(py(n))}, {"r", Num(radius(n.visits))},
                         {"fill", chosen_path[i] ? kChosenColor : kNodeColor}, {"fill-opacity", Num(intensity)},
                         {"stroke", n.terminal ? "#c00000" : "#1b3a57"}, {"stroke-width", n.terminal ? "2" : "0.6"}});
    svg.Close();
  }
  svg.Close();

  // Legend: visit-count scale (size + intensity), the chosen branch, terminal nodes.
  const Rect box{area.right() + 24, area.y, kWidth - area.right() - 32, 190};
  svg.Open("g", {{"class", "legend"}});
  svg.Empty("rect", {{"x", Num(box.x)}, {"y", Num(box.y)}, {"width", Num(box.w)}, {"height", Num(box.h)},
                     {"fill", "#ffffff"}, {"stroke", "#bbbbbb"}});
  svg.Label(box.x + 8, box.y + 18, "visits (size, shade)");
  std::vector<int> levels = {1, std::max(1, root.visits / 10), std::max(1, root.visits)};
  levels.erase(std::unique(levels.begin(), levels.end()), levels.end());
  for (std::size_t k = 0; k < levels.size(); ++k) {
    const double cy = box.y + 40 + 26 * static_cast<double>(k);
    svg.Empty("circle", {{"cx", Num(box.x + 24)}, {"cy", Num(cy)}, {"r", Num(radius(levels[k]))},
                         {"fill", kNodeColor}, {"fill-opacity", Num(0.15 + 0.85 * std::sqrt(levels[k] / max_visits))},
                         {"stroke", "#1b3a57"}, {"stroke-width", "0.6"}});
    svg.Label(box.x + 48, cy + 4, std::to_string(levels[k]));
  }
  const double ly = box.y + 130;
  svg.Empty("line", {{"x1", Num(box.x + 10)}, {"x2", Num(box.x + 38)}, {"y1", Num(ly)}, {"y2", Num(ly)},
                     {"stroke", kChosenColor}, {"stroke-width", "3"}, {"stroke-dasharray", "7 3"}});
  svg.Label(box.x + 48, ly + 4, "chosen branch");
  svg.Empty("circle", {{"cx", Num(box.x + 24)}, {"cy", Num(ly + 26)}, {"r", "5"}, {"fill", "#ffffff"},
                       {"stroke", "#c00000"}, {"stroke-width", "2"}});
  svg.Label(box.x + 48, ly + 30, "left the lane");
  svg.Close();
  svg.Label(area.x, kHeight - 8, "rows: depth below the decision (one row per step); edges from a node: actions +0.1, 0, \xE2\x88\x92" "0.1 rad left to right");
  return svg.Finish();
}

}  // namespace ra::plots
