#include "progress.h"

#include <cstdio>

#include <unistd.h>

namespace rolldem {

ProgressMeter::ProgressMeter(std::string unit, bool enabled)
    : unit_(std::move(unit)), enabled_(enabled), start_(std::chrono::steady_clock::now()),
      last_(start_) {}

bool ProgressMeter::stderr_is_terminal() { return ::isatty(STDERR_FILENO) == 1; }

void ProgressMeter::update(double fraction, long long count) {
  if (!enabled_) return;
  const auto now = std::chrono::steady_clock::now();
  if (drawn_ && now - last_ < std::chrono::milliseconds(250)) return;
  last_ = now;
  drawn_ = true;
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const double rate = elapsed > 0.0 ? count / elapsed : 0.0;
  // The time left at the rate so far; not known before any progress.
  char left[32] = "time left unknown";
  if (fraction > 0.0)
    std::snprintf(left, sizeof left, "%.0f s left", elapsed * (1.0 - fraction) / fraction);
  std::fprintf(stderr, "\r%5.1f%%  %.0f %s/s  %s   ", 100.0 * fraction, rate, unit_.c_str(), left);
  std::fflush(stderr);
}

void ProgressMeter::finish() {
  if (enabled_ && drawn_) std::fprintf(stderr, "\n");
}

}  // namespace rolldem
