// One kind of job (rank, train, mpc, tune): how its request is validated and normalised,
// and how it runs. Kinds live in <kind>_job.cc and are added to the registry by
// RegisterBuiltinKinds (job_kinds.cc); every engine is always linked, so every kind is
// always there.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "common/error.h"
#include "common/run_control.h"
#include "service/service_config.h"

namespace ra::service {

struct JobArtifact {
  std::string name;          // unique per job ("report.json")
  std::string kind;          // model | trajectory | tree | report | curve
  std::string content_type;  // served with it
  std::string data;
  std::string id;            // optional: preset when the result must name it (models)
};

struct JobOutput {
  nlohmann::json result;              // stored and returned as the job's "result"
  std::vector<JobArtifact> artifacts;
  std::int64_t sim_steps = 0;         // simulator steps spent (metrics)
};

// Where a job's work runs when it is split into tasks (task_runner.h): each spec becomes a
// task that this or any other worker sharing the store claims and runs through the kind's
// RunTask. Results come back in the specs' order, whatever order the tasks finished in.
class TaskRunner {
 public:
  virtual ~TaskRunner() = default;
  // `progress(finished)`: tasks of this batch finished so far. Fails with kCancelled, or
  // with the error of a task that failed.
  virtual Result<std::vector<nlohmann::json>> RunTasks(const std::vector<nlohmann::json>& specs,
                                                       const std::function<void(int finished)>& progress) = 0;
  // How many work items (a rank job: episodes) one task should hold.
  virtual int ItemsPerTask() const = 0;
};

struct JobContext {
  const nlohmann::json& config;  // the normalised config (JobKind::Normalize's output)
  const RunControl& control;     // progress and cancellation
  int threads = 0;               // threads the engine may use (0 = all cores)
  TaskRunner* tasks = nullptr;   // set: split the work into tasks there; null: run it all here
};

struct JobWork;  // job_work.h

class JobKind {
 public:
  virtual ~JobKind() = default;
  virtual std::string_view Name() const = 0;
  // Whether `rewards` is required (true), optional (false) … and how many at most.
  virtual int MinRewards() const { return 1; }
  virtual int MaxRewards() const { return 1; }
  // The count this server admits: MaxRewards within --max-rewards (a kind with its own
  // server cap, the study's, overrides it).
  virtual int RewardCap(const JobLimits& limits) const { return std::min(MaxRewards(), limits.max_rewards); }
  // Kinds whose rewards play named roles (gate: {"candidate", "baseline"}) take one
  // reward per role key instead of a `rewards` list; resolved into `rewards` in this order.
  virtual std::vector<std::string> RewardRoles() const { return {}; }
  // `request` has "rewards" already resolved to [{name, source, params}] and no
  // "kind"/"force". Reads every other key strictly (unknown ⇒ error naming it), applies
  // the limits and returns the complete config with every default filled in, so that
  // equal configs serialise to equal text (the cache key).
  virtual Result<nlohmann::json> Normalize(const nlohmann::json& request,
                                           const JobLimits& limits) const = 0;
  // The work a job of `config` (Normalize's output with "kind" and "rewards") will do:
  // every environment it simulates, every ranking, every training (job_work.h). PrepareJob
  // checks the declaration against the server's caps for every kind alike (AdmitWork), so
  // Normalize applies only the caps particular to its kind.
  virtual Status DeclareWork(const nlohmann::json& config, JobWork& work) const = 0;
  virtual Result<JobOutput> Run(const JobContext& context) const = 0;
  // One task of a job whose Run handed `spec` to context.tasks (in any worker process);
  // its result is what Run gets back for it. `context.config` is the job's config.
  virtual Result<nlohmann::json> RunTask(const JobContext& /*context*/, const nlohmann::json& /*spec*/) const {
    return MakeError(ErrorKind::kInternal, "no_tasks", "jobs of kind '" + std::string(Name()) + "' have no tasks");
  }
};

class JobKindRegistry {
 public:
  void Add(std::shared_ptr<const JobKind> kind) { kinds_[std::string(kind->Name())] = std::move(kind); }
  const JobKind* Find(std::string_view name) const {
    auto it = kinds_.find(std::string(name));
    return it == kinds_.end() ? nullptr : it->second.get();
  }
  std::vector<std::string> Names() const {
    std::vector<std::string> out;
    for (const auto& [name, _] : kinds_) out.push_back(name);
    return out;
  }

 private:
  std::map<std::string, std::shared_ptr<const JobKind>> kinds_;
};

// 422 "over_limit" naming `field` when value > cap (a service cap, documented).
inline Status CapAt(std::int64_t value, std::int64_t cap, const std::string& field) {
  if (value <= cap) return {};
  Error e{ErrorKind::kLimit, "over_limit",
          field + ": " + std::to_string(value) + " is over this server's cap of " + std::to_string(cap),
          {}, field};
  return std::unexpected(std::move(e));
}

// A request or stored config without the keys the generic layer owns (kind, rewards,
// from_job): what an engine's own strict FromJson reads.
inline nlohmann::json WithoutGenericKeys(const nlohmann::json& config) {
  nlohmann::json j = config;
  j.erase("kind");
  j.erase("rewards");
  j.erase("from_job");
  return j;
}

// rank (mcts), train (dqn), mpc and tune (baselines), gate (gate/), study (experiments/).
void RegisterBuiltinKinds(JobKindRegistry& registry);

}  // namespace ra::service
