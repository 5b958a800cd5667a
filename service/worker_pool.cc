#include "service/worker_pool.h"

#include <chrono>

#include <spdlog/spdlog.h>

#include "service/api_error.h"
#include "service/progress_reporter.h"

namespace ra::service {

using Clock = std::chrono::steady_clock;

WorkerPool::WorkerPool(const ServiceConfig& config, Store& store, const JobKindRegistry& kinds,
                       Metrics& metrics, JobEvents& events)
    : config_(config), store_(store), kinds_(kinds), metrics_(metrics), events_(events) {}

WorkerPool::~WorkerPool() { Shutdown(); }

void WorkerPool::Start() {
  for (int i = 0; i < std::max(1, config_.workers); ++i) threads_.emplace_back([this, i] { Loop(i); });
}

void WorkerPool::Notify() {
  {
    std::lock_guard lock(mu_);
    pending_ = true;
  }
  wake_.notify_one();
}

bool WorkerPool::CancelRunning(const std::string& job_id) {
  std::lock_guard lock(mu_);
  auto it = running_.find(job_id);
  if (it == running_.end()) return false;
  it->second->cancel.store(true);
  return true;
}

int WorkerPool::Running() const {
  std::lock_guard lock(mu_);
  return static_cast<int>(running_.size());
}

void WorkerPool::Shutdown() {
  {
    std::unique_lock lock(mu_);
    if (threads_.empty()) return;
    stopping_ = true;
    wake_.notify_all();
    const auto grace = std::chrono::duration<double>(std::max(0.0, config_.shutdown_grace_s));
    if (!running_.empty()) {
      spdlog::info("event=shutdown running={} grace_s={}", running_.size(), config_.shutdown_grace_s);
    }
    idle_.wait_for(lock, grace, [&] { return running_.empty(); });
    for (auto& [id, slot] : running_) {
      slot->requeue.store(true);
      slot->cancel.store(true);
    }
  }
  for (auto& t : threads_) t.join();
  threads_.clear();
}

void WorkerPool::Loop(int index) {
  while (true) {
    {
      std::lock_guard lock(mu_);
      if (stopping_) return;
      pending_ = false;
    }
    auto claimed = store_.ClaimNextJob();
    if (!claimed) {
      spdlog::error("event=claim_failed worker={} error=\"{}\"", index, claimed.error().message);
    } else if (claimed->has_value()) {
      events_.Notify();
      RunJob(**claimed);
      continue;
    }
    std::unique_lock lock(mu_);
    // Poll the store now and then too: another process may share it.
    wake_.wait_for(lock, std::chrono::seconds(1), [&] { return stopping_ || pending_; });
  }
}

void WorkerPool::RunJob(const JobRecord& job) {
  auto slot = std::make_shared<Slot>();
  {
    std::lock_guard lock(mu_);
    running_[job.id] = slot;
    metrics_.SetRunningLocal(static_cast<int>(running_.size()));
  }
  const auto start = Clock::now();
  spdlog::info("event=job_start job={} kind={} attempt={}", job.id, job.kind, job.attempts);
  Result<JobOutput> output = MakeError(ErrorKind::kInternal, "unknown_kind",
                                       "this server cannot run jobs of kind '" + job.kind + "'");
  const JobKind* kind = kinds_.Find(job.kind);
  auto config = nlohmann::json::parse(job.config_json, nullptr, false);
  if (kind != nullptr && !config.is_discarded()) {
    ProgressReporter progress(store_, events_, job.id, config_.progress_interval_s, slot->cancel);
    RunControl control;
    control.cancel = &slot->cancel;
    control.on_progress = [&progress](double f) { progress.Report(f); };
    try {
      output = kind->Run(JobContext{config, control, config_.job_threads});
    } catch (const std::exception& e) {
      output = MakeError(ErrorKind::kInternal, "engine_exception", std::string("the engine threw: ") + e.what());
    }
    if (!output && slot->cancel.load() && output.error().kind != ErrorKind::kCancelled) {
      // An engine that noticed the flag late may fail otherwise; the cancel wins.
      output = MakeError(ErrorKind::kCancelled, "cancelled", "cancelled");
    }
    if (output && slot->requeue.load()) {
      slot->requeue.store(false);  // it finished after all: keep the result
    }
  }
  const double seconds = std::chrono::duration<double>(Clock::now() - start).count();
  WriteOutcome(job, std::move(output), *slot, seconds);
  {
    std::lock_guard lock(mu_);
    running_.erase(job.id);
    metrics_.SetRunningLocal(static_cast<int>(running_.size()));
  }
  idle_.notify_all();
  events_.Notify();
}

void WorkerPool::WriteOutcome(const JobRecord& job, Result<JobOutput> output, const Slot& slot,
                              double seconds) {
  if (!output && output.error().kind == ErrorKind::kCancelled && slot.requeue.load()) {
    if (auto s = store_.RequeueJob(job.id); !s) {
      spdlog::error("event=requeue_failed job={} error=\"{}\"", job.id, s.error().message);
    }
    spdlog::info("event=job_requeued job={} reason=shutdown", job.id);
    return;
  }
  JobOutcome outcome;
  if (output) {
    outcome.state = JobState::kSucceeded;
    outcome.result_json = DumpJson(output->result);
    for (auto& a : output->artifacts) {
      outcome.artifacts.push_back({a.id, job.id, a.name, a.kind, a.content_type, 0, "", std::move(a.data)});
    }
    metrics_.AddSimSteps(output->sim_steps);
  } else {
    outcome.state = output.error().kind == ErrorKind::kCancelled ? JobState::kCancelled : JobState::kFailed;
    outcome.error_json = DumpJson(ErrorJson(output.error()));
  }
  if (auto s = store_.FinishJob(job.id, outcome); !s) {
    spdlog::error("event=finish_failed job={} error=\"{}\"", job.id, s.error().message);
    (void)store_.RequeueJob(job.id);  // never leave it running
    return;
  }
  metrics_.JobFinished(job.kind, outcome.state, seconds);
  spdlog::info("event=job_end job={} kind={} state={} seconds={:.3f}{}", job.id, job.kind,
               JobStateName(outcome.state), seconds,
               output ? "" : " error=\"" + output.error().message + "\"");
}

}  // namespace ra::service
