#include "experiments/ranking_agreement/compare.h"

#include <algorithm>

namespace ra::experiments {

Order OrderBy(const std::vector<std::string>& names, const std::vector<double>& steps,
              const std::vector<double>& abs_d) {
  std::vector<std::size_t> idx(names.size());
  for (std::size_t i = 0; i < idx.size(); ++i) idx[i] = i;
  std::stable_sort(idx.begin(), idx.end(), [&](std::size_t a, std::size_t b) {
    if (steps[a] != steps[b]) return steps[a] > steps[b];
    return abs_d[a] < abs_d[b];
  });
  Order o;
  o.rank_of.assign(names.size(), 0);
  for (std::size_t r = 0; r < idx.size(); ++r) {
    o.names.push_back(names[idx[r]]);
    o.rank_of[idx[r]] = static_cast<int>(r) + 1;
  }
  return o;
}

Comparison Compare(const std::vector<std::string>& names, const SideScores& first,
                   const SideScores& second) {
  Comparison c;
  c.first = OrderBy(names, first.mean_steps, first.mean_abs_d);
  c.second = OrderBy(names, second.mean_steps, second.mean_abs_d);
  c.steps = Kendall(first.mean_steps, second.mean_steps);
  // Negated ranks and offsets: larger is better on every axis τ compares.
  std::vector<double> r1, r2, d1, d2;
  for (std::size_t i = 0; i < names.size(); ++i) {
    r1.push_back(-c.first.rank_of[i]);
    r2.push_back(-c.second.rank_of[i]);
    d1.push_back(-first.mean_abs_d[i]);
    d2.push_back(-second.mean_abs_d[i]);
  }
  c.orders = Kendall(r1, r2);
  c.abs_d = Kendall(d1, d2);
  return c;
}

}  // namespace ra::experiments
