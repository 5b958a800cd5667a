// A ranking's episodes as tasks of the job running it (rank jobs, and the study's MCTS
// ladders): every range cut into chunks of ItemsPerTask() episodes that any worker
// claims, the records put back in range order (mcts/episode_tasks.h).
#pragma once

#include <vector>

#include <nlohmann/json.hpp>

#include "common/error.h"
#include "mcts/episode_tasks.h"
#include "mcts/rank.h"
#include "service/jobs/job_kind.h"

namespace ra::service {

// Each task spec is `tag` plus {"config": a level's RankConfig, "candidate": name,
// "first", "count"}.
mcts::EpisodeExecutor EpisodeTaskExecutor(TaskRunner& tasks, const nlohmann::json& tag = nlohmann::json::object());

// Runs such a spec's episodes on ctx.threads threads; the candidate is the reward of that
// name in the job's config (ctx.config["rewards"]).
Result<nlohmann::json> RunEpisodeTask(const JobContext& ctx, const nlohmann::json& spec);

}  // namespace ra::service
