// A sweep's runs: planned from the axes, checked by the scene itself before any starts, and run
// in parallel, skipping the finished ones (run_status.h).
#pragma once

#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "sweep_axes.h"

namespace rolldem {

struct SweepRun {
  SweepPoint point;
  std::filesystem::path folder;       // out / run_folder_name(point)
  std::vector<std::string> command;   // executable --out FOLDER --KEY VALUE ... extra...
};

// One run per point of the axes, in the product's order. A key k_s becomes the flag --k-s.
std::vector<SweepRun> plan_runs(const std::filesystem::path& executable, const std::vector<SweepAxis>& axes,
                                const std::vector<std::string>& extra, const std::filesystem::path& out);

// The configuration the run would use: its command with --print-config. Throws
// std::runtime_error with the scene's error line when the scene refuses the command.
std::string planned_config(const SweepRun& run);

// The runs (indices) whose folder does not hold a finished run of `configs[i]`.
std::vector<std::size_t> unfinished_runs(const std::vector<SweepRun>& runs, const std::vector<std::string>& configs);

struct SweepOutcome {
  std::size_t skipped = 0, succeeded = 0, failed = 0;
  bool interrupted = false;
};

// Runs the unfinished runs, at most `jobs` at once: each folder emptied first, the scene's
// stdout and stderr in log.txt, status.json when it ends. One line per run on `progress`.
SweepOutcome run_sweep(const std::vector<SweepRun>& runs, const std::vector<std::string>& configs, int jobs,
                       std::FILE* progress);

}  // namespace rolldem
