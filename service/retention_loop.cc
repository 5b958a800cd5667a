#include "service/retention_loop.h"

#include <spdlog/spdlog.h>

#include <chrono>

#include "service/store/retention_gc.h"

namespace ra::service {

RetentionLoop::RetentionLoop(const RetentionConfig& config, JobRetention& store, JobEvents& events)
    : config_(config), store_(store), events_(events) {}

RetentionLoop::~RetentionLoop() { Stop(); }

void RetentionLoop::Start() {
  if (!config_.On() || thread_.joinable()) return;
  thread_ = std::thread([this] { Run(); });
}

void RetentionLoop::Stop() {
  {
    std::lock_guard lock(mu_);
    stop_ = true;
  }
  cv_.notify_all();
  if (thread_.joinable()) thread_.join();
}

std::int64_t RetentionLoop::passes() const {
  std::lock_guard lock(mu_);
  return passes_;
}

void RetentionLoop::Run() {
  const auto interval = std::chrono::duration_cast<std::chrono::steady_clock::duration>(
      std::chrono::duration<double>(config_.interval_s));
  for (;;) {
    GcOptions options;
    options.policy = config_.policy;
    // A failed pass (the store unreachable) is logged and tried again next interval.
    if (auto report = RunGc(store_, options); !report) {
      spdlog::error("event=gc_failed error=\"{}\"", report.error().message);
    } else {
      if (!report->deleted.empty()) events_.Notify();
      spdlog::info("event=gc deleted={} freed_bytes={} store_bytes_before={} store_bytes_after={}",
                   report->deleted.size(), report->freed_bytes, report->disk_bytes_before, report->disk_bytes_after);
    }
    std::unique_lock lock(mu_);
    ++passes_;
    if (cv_.wait_for(lock, interval, [this] { return stop_; })) return;
  }
}

}  // namespace ra::service
