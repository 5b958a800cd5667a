// The ranking-agreement study across difficulty ladders (issue 17): where the rewards
// differ, does the MCTS order agree with the order of DQN agents trained at each level,
// and does a reward that needs less planning also learn faster?
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "mcts/ladder_config.h"
#include "mcts/mcts_config.h"

namespace ra::cli {

struct LadderStudyArgs {
  std::vector<std::string> specs;  // reward spec files
  std::string out_dir;
  mcts::LadderConfig speed_ladder;           // axis speed
  mcts::LadderConfig budget_ladder;          // axis iterations
  std::vector<std::int64_t> dqn_checkpoints; // training budgets of the learning-speed side
  double budget_speed = 10.0;                // speed of the budget comparison, m/s
  int tracks = 20;
  std::uint64_t seed0 = 0;
  std::int64_t dqn_steps = 200000;
  int train_seeds = 5;
  std::string variant = "steering";
  // Observations stacked per network input (dqn frame_stack): 4 with variant "spec" is the
  // paper-faithful agent (its 10-number state, from which the steering angle can be inferred).
  int frame_stack = 1;
  // MCTS rollout policies to compare against the same agents; the first is the main one.
  std::vector<mcts::RolloutPolicy> rollouts = {mcts::RolloutPolicy::kRandom};
  int iterations = 200;
  int max_steps = 1000;
  int threads = 0;
  int bootstrap = 1000;
  std::string command_line;
};

// Writes results.json and results.md into args.out_dir; returns the CLI exit code.
int RunLadderStudy(const LadderStudyArgs& args);

}  // namespace ra::cli
