// A thread-safe progress callback for RunControl that draws a bar with an ETA on a
// terminal (and nothing otherwise, so pipes and CI logs stay clean).
#pragma once

#include <chrono>
#include <functional>
#include <memory>
#include <mutex>
#include <string>

namespace ra::cli {

class ProgressBar {
 public:
  explicit ProgressBar(std::string label);
  ~ProgressBar();
  // The callback to put in RunControl::on_progress (empty when not on a terminal).
  std::function<void(double)> Callback();

 private:
  void Update(double fraction);
  std::string label_;
  bool enabled_;
  bool drawn_ = false;
  std::mutex mutex_;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_draw_;
};

}  // namespace ra::cli
