// Separate processes for the runs of a sweep (posix_spawn), at most N at once.
#pragma once

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace rolldem {

struct Job {
  std::vector<std::string> argv;  // argv[0] is the executable's path
  std::filesystem::path log;      // receives the job's stdout and stderr
};

struct JobResult {
  int exit_code = 0;          // 128 + N when killed by signal N; 127 when it could not start
  double wall_seconds = 0.0;  // s
};

// Runs `jobs` with at most `parallel` at once, calling `done(index, result)` as each ends (in
// the caller's thread). On SIGINT or SIGTERM it stops starting jobs, forwards SIGTERM to the
// running ones, waits for them without reporting them, and returns false.
bool run_jobs(const std::vector<Job>& jobs, int parallel,
              const std::function<void(std::size_t, const JobResult&)>& done);

struct Captured {
  int exit_code = 0;
  std::string out, err;  // stdout and stderr
};

// Runs one short command to its end and returns what it printed.
Captured run_captured(const std::vector<std::string>& argv);

}  // namespace rolldem
