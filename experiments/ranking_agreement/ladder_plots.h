// SVG plots of the ladder study, drawn from its results.json (so a committed run can be
// drawn again without rerunning it): per MCTS rollout policy, the MCTS ladder (mean steps
// per speed level and reward, 95 % CI band) with the DQN agents' means on the same axes
// (ladder_<rollout>.svg), and planning budget against learning speed (budget.svg: MCTS
// steps against search iterations beside DQN steps against training steps).
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "common/error.h"

namespace ra::experiments {

struct PlotFile {
  std::string name;  // file name, e.g. "ladder_random.svg"
  std::string svg;
};

// The DQN means per level ("speed_ladder"/"budget_ladder" → "dqn", as LadderStudyJson
// writes them) recovered from results.md's mean-steps tables, for results.json files
// written before those keys existed: whole steps, no interval, "source": "results.md".
// Leaves `results` as it is when it has the keys or the tables are not found.
void AddDqnFromMarkdown(nlohmann::json& results, const std::string& markdown);

// Fails with kInvalidArgument when `results` is not a ladder study's results.json (no
// "rollouts" with speed ladders). The DQN lines and budget.svg need the "dqn" keys.
Result<std::vector<PlotFile>> LadderStudyPlots(const nlohmann::json& results);

}  // namespace ra::experiments
