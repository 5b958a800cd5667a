// Everything `rewardaudit serve` can be told, with defaults. Caps bound what one
// request may ask for (422 naming the field beyond them); docs/service.md lists them.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "service/http/http_server.h"
#include "service/store/retention_gc.h"
#include "service/webhooks/webhook_dispatcher.h"
#include "service/worker/lease_defaults.h"

namespace ra::service {

struct JobLimits {
  int max_tracks = 1000;                  // tracks.count per job
  int max_rewards = 16;                   // reward candidates per job
  int max_study_rewards = 64;             // rewards of a study job (the reward suite has 36)
  int max_iterations = 20000;             // mcts.iterations per decision
  int max_rollout_depth = 1000;           // mcts.depth, steps
  int max_episode_steps = 10000;          // env.max_steps
  std::int64_t max_train_steps = 2000000; // dqn training steps
  int max_tune_evaluations = 500;         // tune evaluations
  // Totals estimated from the whole config (work_caps.h):
  double max_sim_steps = 5e10;            // simulator steps of a rank or tune job (≈ 1.5 h on 2 cores)
  double max_train_work = 2e12;           // multiply-adds of a train job (≈ 30× the default run)
  double max_study_work = 1e14;           // multiply-adds of a study job's trainings (≈ 1500 default runs)
  std::int64_t max_track_points = 4000000;   // centerline samples per track (32 B each)
  std::int64_t max_replay_bytes = 1ll << 30; // DQN replay buffer
  std::int64_t max_artifact_bytes = 256ll << 20;  // one artifact a job stores (the job fails beyond)
};

class JobKind;

// Where jobs run: worker processes the server supervises (a crash, hang or runaway
// allocation ends one attempt of one job), or threads of the server (embedding, tests
// with in-process kinds; no containment).
enum class Isolation { kProcess, kThread };

struct WorkerProcessConfig {
  std::string binary;                 // the rewardaudit executable ("" = this one, /proc/self/exe)
  int max_attempts = kDefaultMaxAttempts;  // crashes (or lost leases) before a job fails for good
  std::int64_t memory_limit_mb = 4096;  // address-space limit per worker (RLIMIT_AS); 0 = none
  double cancel_grace_s = 0.5;        // a cancelled job's worker is killed if still running after this
  double job_timeout_s = 3600;        // a job running longer is killed and fails; 0 = no deadline
  double lease_s = kDefaultLeaseS;    // claim lease, renewed every heartbeat_s
  double heartbeat_s = kDefaultHeartbeatS;  // lease renewal (and cancel check) interval
  bool fault_injection = false;       // test only: the "fault" job kind (abort, segv, hang, alloc)
  // Test only, with fault_injection: passed to every worker (service/worker/fault_hold.h).
  int fault_hold_after_claims = 0;
  std::string fault_hold_on = "any";
  std::string fault_marker;
};

// The server's periodic GC (docs/operations.md, "Retention"): off unless a limit is set.
struct RetentionConfig {
  RetentionPolicy policy;    // both limits 0 (the default): nothing is ever deleted
  double interval_s = 3600;  // between passes (the first at start), s; 0 = no passes
  bool On() const { return !policy.Off() && interval_s > 0; }
};

struct ServiceConfig {
  std::string db_path = "rewardaudit.db";  // SQLite file (created when missing) or postgresql:// URL
  HttpServerOptions http;                  // host, port, body limit, threads
  int workers = 1;                         // jobs run at once (worker processes or threads)
  Isolation isolation = Isolation::kThread;  // `serve` uses kProcess
  WorkerProcessConfig process;             // worker processes (isolation kProcess)
  int job_threads = 0;                     // threads per job (0 = all cores)
  int task_size = 5;                       // episodes per task of a rank job (worker processes); 0 = jobs whole
  std::string token;                       // bearer token for mutating routes; empty = open
  std::string read_token;                  // bearer token for reads (or `token`); empty = reads open
  double plot_replay_steps_per_minute = 1e8;  // plot replays per client without a token (replay_budget.h)
  int max_queue = 100;                     // queued jobs beyond which submissions get 429
  int max_wait_s = 60;                     // cap of ?wait= on GET /v1/jobs/{id}
  double shutdown_grace_s = 5;             // running jobs may finish this long, then re-queue
  double progress_interval_s = 0.25;       // least time between progress writes of a job
  JobLimits limits;
  WebhookConfig webhooks;                  // job-end notifications; off while allow is empty
  RetentionConfig retention;               // periodic GC of finished jobs; off by default
  std::vector<std::shared_ptr<const JobKind>> extra_kinds;  // tests add kinds here
};

}  // namespace ra::service
