// The --quality presets of the scene executables, each measured against the scene's converged
// reference by rolldem-study scenes (docs/speed-accuracy.md has the numbers and commands).
#pragma once

#include <vector>

#include "scene_run.h"

namespace rolldem {

const std::vector<QualityPreset>& panel_quality_presets();
const std::vector<QualityPreset>& slope_quality_presets();

}  // namespace rolldem
