// The marker of a finished run: status.json in its folder, written atomically by the sweep when
// the run's process ends (whatever its exit code). A folder without it was interrupted or has not
// run. A run counts as finished, and a resumed sweep skips it, when its status says exit code 0
// and its config.toml is the configuration the sweep would run now.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace rolldem {

struct RunStatus {
  int exit_code = 0;          // of the scene process; 128 + N when killed by signal N
  double wall_seconds = 0.0;  // s, from start to exit, as the sweep measured it
};

void write_run_status(const std::filesystem::path& folder, const RunStatus& status,
                      const std::vector<std::string>& command);

// nullopt when the folder has no readable status.json.
std::optional<RunStatus> read_run_status(const std::filesystem::path& folder);

bool run_finished(const std::filesystem::path& folder, const std::string& config_toml);

}  // namespace rolldem
