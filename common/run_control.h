// How long-running work (a ranking, a training, a solve) reports progress and learns it
// should stop; the CLI draws a bar from it, the service writes it to the store.
#pragma once

#include <atomic>
#include <functional>

namespace ra {

struct RunControl {
  // Called with the fraction done in [0, 1]; may be empty. Called from worker threads,
  // possibly concurrently: it must be thread-safe.
  std::function<void(double fraction)> on_progress;
  // When set and true, the work stops soon and returns ErrorKind::kCancelled.
  const std::atomic<bool>* cancel = nullptr;

  bool Cancelled() const { return cancel != nullptr && cancel->load(std::memory_order_relaxed); }
  void Progress(double fraction) const {
    if (on_progress) on_progress(fraction);
  }
};

}  // namespace ra
