// Reading what a scene run leaves in its folder (scenes/scene_run.h): CSV columns by name and
// the snapshot files. Used by the sweep's summary and by rolldem-study.
#pragma once

#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace rolldem {

// The named columns of a CSV file with a header row; a column the file lacks is absent from
// the map, a missing cell is NaN. An unreadable file gives an empty map.
std::map<std::string, std::vector<double>> read_columns(const std::filesystem::path& path,
                                                        const std::vector<std::string>& names);

// The snapshot CSV files of a run folder by displacement (snapshot-6.0mm.csv: 6.0e-3 m).
std::map<double, std::filesystem::path> snapshot_files(const std::filesystem::path& folder);

}  // namespace rolldem
