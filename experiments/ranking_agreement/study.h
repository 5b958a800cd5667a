// What both ranking-agreement studies (speed_study.h, ladder_study.h) take from their
// caller: the rewards, already compiled, and a way to show progress. Loading spec files,
// printing and writing results stay with the caller (cli/cmd_experiment.cc).
#pragma once

#include <functional>
#include <memory>
#include <string>

#include "reward/compiled_reward.h"

namespace ra::experiments {

struct StudyReward {
  std::string path;  // spec file, as given (results.json lists it)
  std::string name;  // file stem: the reward's name in every table
  std::shared_ptr<const reward::CompiledReward> reward;
};

// Opens a progress display for one phase of a study ("MCTS ranking at 10 m/s"): the
// returned callback gets the fraction done and may be empty; the display closes when the
// last copy of the callback is destroyed. An empty ProgressFor shows nothing.
using ProgressFor = std::function<std::function<void(double)>(const std::string& label)>;

inline std::function<void(double)> Progress(const ProgressFor& progress_for, const std::string& label) {
  return progress_for ? progress_for(label) : std::function<void(double)>();
}

}  // namespace ra::experiments
