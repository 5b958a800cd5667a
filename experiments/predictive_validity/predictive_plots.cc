// One scatter plot per column of the study: the combined rule's predicted rank of each
// reward against its trained agents' rank (1 = best on both axes); agreement puts every
// point on the dashed diagonal.
#include <fmt/format.h>

#include "experiments/predictive_validity/predictive_study.h"
#include "plots/scatter_svg.h"

namespace ra::experiments {

Result<std::vector<PredictivePlot>> PredictivePlots(const PredictiveScores& scores,
                                                    const std::vector<std::string>& names) {
  std::vector<PredictivePlot> out;
  for (const ScoredLevel& c : scores.columns) {
    plots::ScatterChart chart;
    const RankAgreement& g = c.agreement.at("combined");
    chart.title = fmt::format("Predicted against trained, {} ({})", c.label, c.target);
    chart.subtitle = fmt::format("combined rule: tau {:+.2f} [{:+.2f}, {:+.2f}] over {} rewards", g.tau, g.tau_lo,
                                 g.tau_hi, names.size());
    chart.x_label = "predicted learner rank (combined rule, 1 = best)";
    chart.y_label = "trained agents' rank (1 = best)";
    chart.diagonal = true;
    const std::vector<double>& predicted = c.predicted.at("combined");
    for (std::size_t r = 0; r < names.size(); ++r) chart.points.push_back({names[r], -predicted[r], -c.trained[r]});
    RA_ASSIGN_OR_RETURN(std::string svg, plots::ScatterSvg(chart));
    std::string stem = c.label == "areas" ? "areas" : fmt::format("{}", c.label.substr(0, c.label.find(' ')));
    if (c.target != "steering DQN") stem += "_paper_agent";
    out.push_back({"scatter_" + stem + ".svg", std::move(svg)});
  }
  return out;
}

}  // namespace ra::experiments
