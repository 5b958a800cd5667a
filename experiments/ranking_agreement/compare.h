// Comparing two orders of the same rewards: the ranking's rule (mean steps before leaving
// the lane, ties by mean |d|) applied to each side, and Kendall's τ-b three ways — on the
// mean steps (tied scores stay ties, so τ-b is undefined when a side ties everything), on
// the strict orders, and on mean |d| (the tracking quality that separates rewards once
// both sides keep the lane).
#pragma once

#include <string>
#include <vector>

#include "experiments/ranking_agreement/kendall.h"

namespace ra::experiments {

struct Order {
  std::vector<std::string> names;  // best first
  std::vector<int> rank_of;        // per item index, 1 = best
};

Order OrderBy(const std::vector<std::string>& names, const std::vector<double>& steps,
              const std::vector<double>& abs_d);

// One side's per-reward scores, in the same reward order as the other side's.
struct SideScores {
  std::vector<double> mean_steps;
  std::vector<double> mean_abs_d;
};

struct Comparison {
  Order first, second;
  KendallTau steps;   // on mean steps
  KendallTau orders;  // on the strict orders
  KendallTau abs_d;   // on mean |d|
};

Comparison Compare(const std::vector<std::string>& names, const SideScores& first,
                   const SideScores& second);

}  // namespace ra::experiments
