#include "cli/progress_bar.h"

#include "cli/cli_io.h"

namespace ra::cli {

ProgressBar::ProgressBar(std::string label)
    : label_(std::move(label)), enabled_(StderrIsTerminal()),
      start_(std::chrono::steady_clock::now()), last_draw_(start_) {}

ProgressBar::~ProgressBar() {
  if (drawn_) EndProgress();
}

std::function<void(double)> ProgressBar::Callback() {
  if (!enabled_) return {};
  return [this](double f) { Update(f); };
}

void ProgressBar::Update(double fraction) {
  std::lock_guard lock(mutex_);
  const auto now = std::chrono::steady_clock::now();
  // Redraw at most 10 times a second, and always at the end.
  if (fraction < 1.0 && now - last_draw_ < std::chrono::milliseconds(100)) return;
  last_draw_ = now;
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const double eta = fraction > 0 ? elapsed * (1.0 - fraction) / fraction : -1.0;
  DrawProgress(label_, fraction, eta);
  drawn_ = true;
}

}  // namespace ra::cli
