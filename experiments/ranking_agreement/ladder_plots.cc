#include "experiments/ranking_agreement/ladder_plots.h"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <sstream>

#include <fmt/format.h>

#include "plots/level_chart.h"

namespace ra::experiments {
namespace {

constexpr double kNone = plots::kAbsent;

Error BadResults(const std::string& message) {
  return MakeError(ErrorKind::kInvalidArgument, "bad_results", "ladder plots: " + message).error();
}

const nlohmann::json& Get(const nlohmann::json& j, const char* key) {
  static const nlohmann::json kNull;
  return j.is_object() && j.contains(key) ? j[key] : kNull;
}

double Number(const nlohmann::json& j) { return j.is_number() ? j.get<double>() : kNone; }

std::string LevelText(const nlohmann::json& v) { return v.is_number() ? fmt::format("{:g}", v.get<double>()) : v.dump(); }

// "| a | b |" → {"a", "b"}.
std::vector<std::string> Cells(const std::string& line) {
  std::vector<std::string> out;
  std::string cell;
  for (std::size_t i = 1; i < line.size(); ++i) {
    if (line[i] == '|' && line[i - 1] != '\\') {
      const auto b = cell.find_first_not_of(' '), e = cell.find_last_not_of(' ');
      out.push_back(b == std::string::npos ? "" : cell.substr(b, e - b + 1));
      cell.clear();
    } else {
      cell += line[i];
    }
  }
  return out;
}

// The DQN columns ("DQN <level>") of the first table after `heading` whose header has
// them: per reward, the leading number of each cell ("1000 (0.030)" → 1000).
nlohmann::json DqnTable(const std::string& markdown, const std::string& heading, const nlohmann::json& levels,
                        const std::string& axis) {
  const auto at = markdown.find(heading);
  if (at == std::string::npos) return nullptr;
  std::istringstream in(markdown.substr(at + heading.size()));
  std::string line;
  std::vector<std::size_t> columns;
  nlohmann::json candidates = nlohmann::json::array();
  while (std::getline(in, line)) {
    if (line.rfind("## ", 0) == 0) break;  // next section
    if (line.rfind("|", 0) != 0) {
      if (!candidates.empty()) break;  // the table ended
      columns.clear();
      continue;
    }
    const std::vector<std::string> cells = Cells(line);
    if (cells.empty()) continue;
    if (cells[0] == "reward") {
      columns.clear();
      for (std::size_t c = 1; c < cells.size(); ++c) {
        if (cells[c].rfind("DQN ", 0) == 0) columns.push_back(c);
      }
      continue;
    }
    if (columns.empty() || cells[0].rfind("---", 0) == 0 || !levels.is_array() || columns.size() != levels.size()) {
      continue;
    }
    nlohmann::json rows = nlohmann::json::array();
    for (std::size_t k = 0; k < columns.size(); ++k) {
      const std::string& cell = columns[k] < cells.size() ? cells[columns[k]] : "";
      char* end = nullptr;
      const double v = std::strtod(cell.c_str(), &end);
      rows.push_back({{"level", levels[k]}, {"mean_steps", end == cell.c_str() ? nlohmann::json() : nlohmann::json(v)}});
    }
    candidates.push_back({{"name", cells[0]}, {"levels", rows}});
  }
  if (candidates.empty()) return nullptr;
  return {{"axis", axis}, {"levels", levels}, {"candidates", candidates},
          {"source", "results.md (whole steps, no interval)"}};
}

// Reward names in the order of the study's spec files (their file stems): each reward
// keeps its colour and marker in every plot.
std::vector<std::string> RewardOrder(const nlohmann::json& results) {
  std::vector<std::string> out;
  for (const auto& p : Get(Get(results, "config"), "specs")) {
    if (p.is_string()) out.push_back(std::filesystem::path(p.get<std::string>()).stem().string());
  }
  return out;
}

int StyleIndex(std::vector<std::string>& order, const std::string& name) {
  for (std::size_t i = 0; i < order.size(); ++i) {
    if (order[i] == name) return static_cast<int>(i);
  }
  order.push_back(name);
  return static_cast<int>(order.size() - 1);
}

plots::SeriesStyle McStyle(int i) { return {plots::StyleFor(i).color, "", plots::StyleFor(i).marker}; }
plots::SeriesStyle DqnStyle(int i) { return {plots::StyleFor(i).color, "6 3", plots::StyleFor(i).marker}; }

// Lines of a ladder object ({levels, candidates:[{name, levels:[{mean_steps, ci95}|{skipped}]}]}).
std::vector<plots::LevelLine> Lines(const nlohmann::json& ladder, std::vector<std::string>& order, bool dqn,
                                    const std::string& suffix) {
  std::vector<plots::LevelLine> out;
  for (const auto& c : Get(ladder, "candidates")) {
    const std::string name = Get(c, "name").is_string() ? c["name"].get<std::string>() : "?";
    const int i = StyleIndex(order, name);
    plots::LevelLine line{name + suffix, dqn ? DqnStyle(i) : McStyle(i), dqn, {}, {}, {}};
    bool any_ci = false;
    for (const auto& row : Get(c, "levels")) {
      const nlohmann::json& ci = Get(row, "ci95");
      line.mean.push_back(Get(row, "skipped").is_boolean() && row["skipped"].get<bool>() ? kNone
                                                                                          : Number(Get(row, "mean_steps")));
      line.lo.push_back(ci.is_array() && ci.size() == 2 ? Number(ci[0]) : kNone);
      line.hi.push_back(ci.is_array() && ci.size() == 2 ? Number(ci[1]) : kNone);
      any_ci = any_ci || std::isfinite(line.lo.back());
    }
    if (!any_ci) line.lo.clear(), line.hi.clear();
    out.push_back(std::move(line));
  }
  return out;
}

std::vector<std::string> Levels(const nlohmann::json& ladder) {
  std::vector<std::string> out;
  for (const auto& v : Get(ladder, "levels")) out.push_back(LevelText(v));
  return out;
}

std::string Tau(const nlohmann::json& t) {
  const auto num = [](const nlohmann::json& v) { return v.is_number() ? fmt::format("{:+.2f}", v.get<double>()) : "undefined"; };
  const nlohmann::json& ci = Get(t, "tau_orders_ci95");
  return fmt::format("{} [95 % CI {}, {}]", num(Get(t, "tau_orders")), ci.is_array() && ci.size() == 2 ? num(ci[0]) : "?",
                     ci.is_array() && ci.size() == 2 ? num(ci[1]) : "?");
}

std::vector<plots::LegendEntry> Legend(const std::vector<std::string>& order, bool mcts, bool dqn, double max_steps,
                                       bool dqn_from_markdown) {
  std::vector<plots::LegendEntry> legend;
  for (std::size_t i = 0; i < order.size(); ++i) {
    legend.push_back({order[i], McStyle(static_cast<int>(i)), plots::Sample::kMarker});
  }
  const std::string grey = "#555555";
  if (mcts) legend.push_back({"MCTS: solid, filled", {grey, "", plots::Marker::kCircle}, plots::Sample::kLineAndMarker});
  if (dqn) {
    legend.push_back({"DQN: dashed, hollow", {grey, "6 3", plots::Marker::kCircle},
                      plots::Sample::kLineAndMarker, true});
  }
  legend.push_back({"shade, whisker: 95 % CI", {"#999999", "", plots::Marker::kCircle}, plots::Sample::kBar});
  if (dqn_from_markdown) legend.push_back({"DQN: from results.md, no CI", plots::CeilingStyle(), plots::Sample::kText});
  if (std::isfinite(max_steps)) {
    legend.push_back({fmt::format("max_steps = {:g}", max_steps), plots::CeilingStyle(), plots::Sample::kLine});
  }
  return legend;
}

bool FromMarkdown(const nlohmann::json& dqn) { return Get(dqn, "source").is_string(); }

}  // namespace

void AddDqnFromMarkdown(nlohmann::json& results, const std::string& markdown) {
  if (!results.is_object()) return;
  const nlohmann::json& config = Get(results, "config");
  if (results.contains("speed_ladder") && !Get(results["speed_ladder"], "dqn").is_object()) {
    auto t = DqnTable(markdown, "\n## Speed ladder", Get(Get(config, "speed_ladder"), "levels"), "speed");
    if (!t.is_null()) results["speed_ladder"]["dqn"] = t;
  }
  if (results.contains("budget_ladder") && !Get(results["budget_ladder"], "dqn").is_object()) {
    auto t = DqnTable(markdown, "\n## Planning budget against learning speed", Get(config, "dqn_checkpoints"),
                      "training_steps");
    if (!t.is_null()) results["budget_ladder"]["dqn"] = t;
  }
}

Result<std::vector<PlotFile>> LadderStudyPlots(const nlohmann::json& results) {
  const nlohmann::json& rollouts = Get(results, "rollouts");
  if (!rollouts.is_object() || rollouts.empty()) {
    return std::unexpected(BadResults("no \"rollouts\": not a ladder study's results.json"));
  }
  const nlohmann::json& config = Get(results, "config");
  const double max_steps = Number(Get(config, "max_steps"));
  const nlohmann::json& speed_dqn = Get(Get(results, "speed_ladder"), "dqn");
  const nlohmann::json& budget_dqn = Get(Get(results, "budget_ladder"), "dqn");
  const std::string variant = Get(config, "dqn_variant").is_string() ? config["dqn_variant"].get<std::string>() : "?";
  std::vector<PlotFile> out;
  for (const auto& [rollout, side] : rollouts.items()) {
    const nlohmann::json& ladder = Get(side, "speed_ladder");
    if (!Get(ladder, "levels").is_array()) return std::unexpected(BadResults("rollout " + rollout + " has no speed ladder"));
    std::vector<std::string> order = RewardOrder(results);
    plots::LevelPanel panel{"", "speed (m/s) \xE2\x80\x94 harder \xE2\x86\x92", Levels(ladder), {}};
    panel.lines = Lines(ladder, order, false, " (MCTS)");
    if (speed_dqn.is_object()) {
      for (auto& l : Lines(speed_dqn, order, true, " (DQN)")) panel.lines.push_back(std::move(l));
    }
    plots::LevelChart chart;
    chart.title = fmt::format("Mean steps per speed: MCTS ({} rollouts) and DQN ({})", rollout, variant);
    chart.subtitle = fmt::format("before leaving the lane, one line per reward and side \xC2\xB7 \xCF\x84 on the ladder areas {}",
                                 Tau(Get(side, "areas")));
    chart.ceiling = max_steps;
    chart.panels.push_back(std::move(panel));
    chart.legend = Legend(order, true, speed_dqn.is_object(), max_steps, FromMarkdown(speed_dqn));
    RA_ASSIGN_OR_RETURN(std::string svg, plots::LevelChartSvg(chart));
    out.push_back({"ladder_" + rollout + ".svg", std::move(svg)});
  }
  const nlohmann::json& budget = Get(Get(results, "budget_ladder"), "mcts_ladder");
  if (Get(budget, "levels").is_array() && budget_dqn.is_object()) {
    std::vector<std::string> order = RewardOrder(results);
    const std::string speed = LevelText(Get(config, "budget_speed"));
    const std::string main = Get(Get(config, "mcts"), "rollout").is_string() ? config["mcts"]["rollout"].get<std::string>()
                                                                               : "";
    plots::LevelPanel mcts{fmt::format("MCTS{} at {} m/s", main.empty() ? "" : " (" + main + " rollouts)", speed),
                           "search iterations per decision (K)", Levels(budget), Lines(budget, order, false, " (MCTS)")};
    std::vector<std::string> steps;
    for (const auto& v : Get(budget_dqn, "levels")) {
      steps.push_back(v.is_number() ? fmt::format("{:g}k", v.get<double>() / 1000) : LevelText(v));
    }
    plots::LevelPanel dqn{fmt::format("DQN ({}) at {} m/s", variant, speed), "training steps", steps,
                          Lines(budget_dqn, order, true, " (DQN)")};
    plots::LevelChart chart;
    chart.title = "Planning budget against learning speed: mean steps before leaving the lane";
    chart.subtitle = fmt::format("MCTS per search budget, DQN per training budget \xC2\xB7 \xCF\x84 on the areas {}",
                                 Tau(Get(Get(results, "budget_ladder"), "areas")));
    chart.ceiling = max_steps;
    chart.panels = {std::move(mcts), std::move(dqn)};
    chart.legend = Legend(order, true, true, max_steps, FromMarkdown(budget_dqn));
    RA_ASSIGN_OR_RETURN(std::string svg, plots::LevelChartSvg(chart));
    out.push_back({"budget.svg", std::move(svg)});
  }
  return out;
}

}  // namespace ra::experiments
