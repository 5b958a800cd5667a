// The server's GC thread (docs/operations.md, "Retention"): one RunGc pass every
// interval while a retention limit is set; Stop wakes it and joins, so a shutdown never
// waits out the interval (a pass under way finishes its current batch first).
#pragma once

#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <thread>

#include "service/service_config.h"
#include "service/store/job_retention.h"
#include "service/worker/job_events.h"

namespace ra::service {

class RetentionLoop {
 public:
  RetentionLoop(const RetentionConfig& config, JobRetention& store, JobEvents& events);
  ~RetentionLoop();

  void Start();  // does nothing unless config.On()
  void Stop();   // idempotent

  std::int64_t passes() const;  // passes finished (ok or not), for tests and logs

 private:
  void Run();

  const RetentionConfig config_;
  JobRetention& store_;
  JobEvents& events_;
  mutable std::mutex mu_;
  std::condition_variable cv_;
  bool stop_ = false;
  std::int64_t passes_ = 0;
  std::thread thread_;
};

}  // namespace ra::service
