// Tasks (docs/scale-out.md): a job's work split into units that any worker sharing the
// store claims under a lease, so one rank job's episodes spread over every worker on every
// host. The worker that claimed the job (its coordinator) adds the tasks, runs them
// alongside the others, waits for the rest and merges the results in the specs' order —
// so the job's result does not depend on who ran which task or in what order. A worker
// with no job of its own helps: it claims tasks of any running job (PumpTasks).
//
// A lost worker's tasks are claimed again once their lease lapses (its coordinator's job
// is re-queued by the job lease as before; when it runs again the tasks already done are
// kept, since a task's key is its spec). A task lost max_attempts times fails its job.
#pragma once

#include <atomic>
#include <functional>
#include <string>
#include <vector>

#include "common/run_control.h"
#include "service/worker/fault_hold.h"
#include "service/jobs/job_kind.h"
#include "service/store/store.h"
#include "service/worker/lease_defaults.h"

namespace ra::service {

struct TaskOptions {
  bool enabled = false;      // split jobs whose kind supports it; false: run them whole
  std::string owner;         // lease owner of the slot running them
  double lease_s = kDefaultLeaseS;  // task lease, s
  double heartbeat_s = kDefaultHeartbeatS;  // task lease renewal, s
  int max_attempts = kDefaultMaxAttempts;  // lease lapses before a task fails its job
  int threads = 0;           // task loops at once (0 = all cores); each task runs on one thread
  int items_per_task = 5;    // a rank job: episodes per task
  // How often a coordinator looks for tasks finished elsewhere, s: only while the last
  // ones run on other workers, and a short job's end waited up to 50 ms for it.
  double poll_s = 0.01;
  FaultHold* fault = nullptr;  // test only (fault_hold.h): may hold a claimed task forever
};

// Claims and runs tasks (of `job_id`, or of any running job when empty) on
// options.threads loops until none is left to claim or `stop()` turns true; returns how
// many ran. `on_finished` is called after each task this call finished.
int PumpTasks(Store& store, const JobKindRegistry& kinds, const TaskOptions& options, const std::string& job_id,
              const std::function<bool()>& stop, const std::function<void()>& on_finished = {});

// The coordinator's TaskRunner for one job.
class StoreTaskRunner final : public TaskRunner {
 public:
  StoreTaskRunner(Store& store, const JobKindRegistry& kinds, std::string job_id, TaskOptions options,
                  const RunControl& control)
      : store_(store), kinds_(kinds), job_id_(std::move(job_id)), options_(std::move(options)), control_(control) {}

  Result<std::vector<nlohmann::json>> RunTasks(const std::vector<nlohmann::json>& specs,
                                               const std::function<void(int finished)>& progress) override;
  int ItemsPerTask() const override { return options_.items_per_task; }

 private:
  Store& store_;
  const JobKindRegistry& kinds_;
  std::string job_id_;
  TaskOptions options_;
  const RunControl& control_;
};

// A task's key within its job: a hash of its spec (a re-run job finds the same keys).
std::string TaskKey(const std::string& spec_json);

}  // namespace ra::service
