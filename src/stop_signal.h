// SIGINT and SIGTERM as a request to stop: while a StopSignals lives, either signal only
// records its number (the handler stores to a volatile sig_atomic_t, the one thing a handler
// may safely do), and a run loop polls requested() at the end of each step, then stops there,
// writes its checkpoint and closes its files. The previous handlers come back on destruction.
#pragma once

#include <csignal>

namespace rolldem {

class StopSignals {
 public:
  StopSignals();
  ~StopSignals();
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;

  // The signal received since construction (SIGINT or SIGTERM), or 0.
  int requested() const;

 private:
  struct sigaction previous_int_, previous_term_;
};

// "SIGINT", "SIGTERM" or "a signal".
const char* signal_name(int signal);

}  // namespace rolldem
