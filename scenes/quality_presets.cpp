#include "quality_presets.h"

namespace rolldem {

// The panel's elastic branch does not depend on the plate's speed above 0.18 m/s, and mass
// scaling (which loads it like a faster plate) moves its peak at 6 mm by 0.34% (x25), 0.05%
// (x64) and 0.01% (x100), its load curve by 0.85%, 1.8% and 2.5%: preview scales the mass by
// 64, 8x fewer steps (a scaled step costs more: grains move further a step).
const std::vector<QualityPreset>& panel_quality_presets() {
  static const std::vector<QualityPreset> presets = {
      {"preview", kDefaultDtSafety, 64.0, "mass x64: 8x fewer steps; the elastic branch only"},
      {"standard", kDefaultDtSafety, 1.0, "the defaults"},
      {"reference", 0.4, 1.0, "half the default step"},
  };
  return presets;
}

// The footing's load on the slope is inertial (an impact at the paper's 0.69 m/s): mass
// scaling by 4 raises its peak by 63%, so preview only takes the step to 0.95 of the limit.
const std::vector<QualityPreset>& slope_quality_presets() {
  static const std::vector<QualityPreset> presets = {
      {"preview", 0.95, 1.0, "0.95 of the stable step: no mass scaling, the footing's load is inertial"},
      {"standard", kDefaultDtSafety, 1.0, "the defaults"},
      {"reference", 0.4, 1.0, "half the default step"},
  };
  return presets;
}

}  // namespace rolldem
