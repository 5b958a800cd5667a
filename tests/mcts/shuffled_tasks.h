// Workers as a test sees them, for every test that runs a ranking as tasks: every range
// cut into `chunk`-episode tasks, the tasks run in an order shuffled by `order_seed`, each
// result sent through JSON text.
#pragma once

#include <algorithm>
#include <random>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "mcts/episode_tasks.h"
#include "mcts/rank.h"

namespace ra::mcts {

inline EpisodeExecutor ShuffledTasks(int chunk, unsigned order_seed, int* tasks_run) {
  return [=](const std::vector<Candidate>& candidates, const RankConfig& config,
             const std::vector<EpisodeRange>& ranges,
             const std::function<void(int)>& episodes_done) -> Result<std::vector<std::vector<EpisodeRecord>>> {
    struct Task {
      std::size_t range;
      int first, count;
    };
    std::vector<Task> tasks;
    for (std::size_t r = 0; r < ranges.size(); ++r) {
      for (int f = ranges[r].first; f < ranges[r].first + ranges[r].count; f += chunk) {
        tasks.push_back({r, f, std::min(chunk, ranges[r].first + ranges[r].count - f)});
      }
    }
    std::vector<std::size_t> order(tasks.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::mt19937 rng(order_seed);
    std::shuffle(order.begin(), order.end(), rng);
    std::vector<std::string> wire(tasks.size());
    RankConfig one_thread = config;
    one_thread.threads = 1;
    for (std::size_t i : order) {
      const Task& t = tasks[i];
      const Candidate& c = candidates[static_cast<std::size_t>(ranges[t.range].candidate)];
      wire[i] = EpisodeRecordsToJson(RunEpisodeRange(c, one_thread, t.first, t.count, {})).dump();
      episodes_done(t.count);
      ++*tasks_run;
    }
    std::vector<std::vector<EpisodeRecord>> out(ranges.size());
    for (std::size_t i = 0; i < tasks.size(); ++i) {
      auto records = EpisodeRecordsFromJson(nlohmann::json::parse(wire[i]));
      if (!records) return std::unexpected(records.error());
      auto& dest = out[tasks[i].range];
      dest.insert(dest.end(), records->begin(), records->end());
    }
    return out;
  };
}

}  // namespace ra::mcts
