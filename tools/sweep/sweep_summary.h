// summary.csv: one row per run folder found below a directory, wherever the runs were made.
// Columns: the swept values (read from the folder names), status, exit_code, peak_load (N),
// peak_displacement (m), residual_load (N, the last row of load.csv), dissipated (J, the
// ledger's dissipated energy at the end), band_fraction (the share of grains whose effective
// strain exceeds the band threshold in the last snapshot: a shear-band measure), band_snapshot
// (m, that snapshot's displacement), wall_seconds (s), folder. Missing data: empty cells.
#pragma once

#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include "sweep_axes.h"

namespace rolldem {

struct RunSummary {
  static constexpr double kMissing = std::numeric_limits<double>::quiet_NaN();
  std::string folder;                  // relative to the summarised directory
  SweepPoint point;                    // from the folder's name (empty if it is not KEY=VALUE,...)
  std::string status = "unfinished";  // ok, failed (exit code != 0), or unfinished (no status.json)
  int exit_code = -1;                  // -1: unfinished
  double wall_seconds = kMissing;      // s
  double peak_load = kMissing, peak_displacement = kMissing;  // N, m
  double residual_load = kMissing;     // N
  double dissipated = kMissing;        // J
  double band_fraction = kMissing;     // -
  double band_snapshot = kMissing;     // m
};

RunSummary summarize_run(const std::filesystem::path& folder, double band_strain);

// Every folder below `dir` (at any depth) that holds a config.toml, sorted by path.
std::vector<std::filesystem::path> find_run_folders(const std::filesystem::path& dir);

// The CSV text, rows ordered by their swept values (numbers numerically).
std::string summary_csv(std::vector<RunSummary> rows);

// Summarises every run folder below `dir` into dir/summary.csv (atomically); returns the rows.
std::vector<RunSummary> write_summary(const std::filesystem::path& dir, double band_strain);

}  // namespace rolldem
