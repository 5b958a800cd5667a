#include "service/jobs/episode_task_executor.h"

#include <algorithm>
#include <iterator>
#include <string>

#include "service/jobs/reward_check.h"

namespace ra::service {

mcts::EpisodeExecutor EpisodeTaskExecutor(TaskRunner& tasks, const nlohmann::json& tag) {
  return [&tasks, tag](const std::vector<mcts::Candidate>& candidates, const mcts::RankConfig& config,
                       const std::vector<mcts::EpisodeRange>& ranges, const std::function<void(int)>& episodes_done)
             -> Result<std::vector<std::vector<mcts::EpisodeRecord>>> {
    const int chunk = std::max(1, tasks.ItemsPerTask());
    const nlohmann::json level = mcts::ToJson(config);  // without threads: each worker uses its own
    std::vector<nlohmann::json> specs;
    std::vector<std::size_t> owner;  // spec -> range
    int episodes = 0;
    for (std::size_t r = 0; r < ranges.size(); ++r) {
      for (int first = ranges[r].first; first < ranges[r].first + ranges[r].count; first += chunk) {
        const int count = std::min(chunk, ranges[r].first + ranges[r].count - first);
        nlohmann::json spec = tag;
        spec["config"] = level;
        spec["candidate"] = candidates[static_cast<std::size_t>(ranges[r].candidate)].name;
        spec["first"] = first;
        spec["count"] = count;
        specs.push_back(std::move(spec));
        owner.push_back(r);
        episodes += count;
      }
    }
    int reported = 0;
    const int n_specs = static_cast<int>(specs.size());
    RA_ASSIGN_OR_RETURN(auto results, tasks.RunTasks(specs, [&](int finished) {
      const int now = static_cast<int>(static_cast<std::int64_t>(episodes) * finished / std::max(1, n_specs));
      if (now > reported) episodes_done(now - reported);
      reported = std::max(reported, now);
    }));
    std::vector<std::vector<mcts::EpisodeRecord>> out(ranges.size());
    for (std::size_t i = 0; i < specs.size(); ++i) {
      RA_ASSIGN_OR_RETURN(auto records, mcts::EpisodeRecordsFromJson(results[i]));
      auto& dest = out[owner[i]];
      dest.insert(dest.end(), std::make_move_iterator(records.begin()), std::make_move_iterator(records.end()));
    }
    return out;
  };
}

Result<nlohmann::json> RunEpisodeTask(const JobContext& ctx, const nlohmann::json& spec) {
  if (!spec.is_object() || !spec.contains("config") || !spec.contains("candidate") ||
      !spec.at("candidate").is_string() || !spec.contains("first") || !spec.at("first").is_number_integer() ||
      !spec.contains("count") || !spec.at("count").is_number_integer()) {
    return MakeError(ErrorKind::kInternal, "bad_task", "an episode task needs config, candidate, first and count");
  }
  RA_ASSIGN_OR_RETURN(auto config, mcts::RankConfigFromJson(spec.at("config")));
  config.threads = ctx.threads;
  const std::string name = spec.at("candidate").get<std::string>();
  RA_ASSIGN_OR_RETURN(auto compiled, CompileNamedEntry(ctx.config, name));
  const mcts::Candidate candidate{name, compiled};
  auto records =
      mcts::RunEpisodeRange(candidate, config, spec.at("first").get<int>(), spec.at("count").get<int>(), ctx.control);
  if (ctx.control.Cancelled()) return MakeError(ErrorKind::kCancelled, "cancelled", "task cancelled");
  return mcts::EpisodeRecordsToJson(records);
}

}  // namespace ra::service
