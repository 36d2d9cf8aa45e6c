// A run's folder is named from its swept values, KEY=VALUE joined by commas
// ("rolling=none,k_s=1e6"), so that `collect` reads the values back from folders made anywhere.
#pragma once

#include <optional>
#include <string>

#include "sweep_axes.h"

namespace rolldem {

std::string run_folder_name(const SweepPoint& point);

// The swept values of a folder name; nullopt when the name is not KEY=VALUE[,KEY=VALUE...].
std::optional<SweepPoint> parse_run_folder_name(const std::string& name);

}  // namespace rolldem
