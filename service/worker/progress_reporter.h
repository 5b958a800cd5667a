// Writes a running job's progress and ETA to the store, at most every `interval_s`
// (engines report from many threads, often), and sooner once the ETA has halved below an
// interval. The ETA is elapsed·(1−f)/f once f ≥ 1 %.
// A cancel requested through the store (another process, a restart) sets the flag.
#pragma once

#include <atomic>
#include <chrono>
#include <mutex>
#include <optional>
#include <string>

#include "service/store/job_leases.h"
#include "service/worker/job_events.h"

namespace ra::service {

class ProgressReporter {
 public:
  ProgressReporter(JobLeases& store, JobEvents& events, std::string job_id, double interval_s,
                   std::atomic<bool>& cancel)
      : store_(store), events_(events), job_id_(std::move(job_id)), interval_(interval_s),
        cancel_(cancel), start_(std::chrono::steady_clock::now()), last_write_(start_) {}

  // Thread-safe; cheap when no write is due.
  void Report(double fraction);

 private:
  JobLeases& store_;
  JobEvents& events_;
  std::string job_id_;
  std::chrono::duration<double> interval_;
  std::atomic<bool>& cancel_;
  std::chrono::steady_clock::time_point start_;
  std::mutex mu_;
  std::chrono::steady_clock::time_point last_write_;
  double best_ = 0;
  std::optional<double> written_eta_;  // the ETA of the last write, s
};

}  // namespace ra::service
