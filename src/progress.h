// Progress of a long run on stderr (percent, rate, time left), only when stderr is a terminal.
#pragma once

#include <chrono>
#include <string>

namespace rolldem {

class ProgressMeter {
 public:
  // `unit`: what the rate counts ("steps").
  explicit ProgressMeter(std::string unit, bool enabled);
  // fraction in [0, 1], count = steps done so far. Redraws at most 4 times a second.
  void update(double fraction, long long count);
  void finish();

  static bool stderr_is_terminal();

 private:
  std::string unit_;
  bool enabled_;
  std::chrono::steady_clock::time_point start_, last_;
  bool drawn_ = false;
};

}  // namespace rolldem
