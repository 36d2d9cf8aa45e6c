#include "quality_presets.h"

namespace rolldem {

// The panel's load is set by its loading rate, not by the step: mass scaling (which loads it
// like a faster plate) moves the load at 6 mm by 0.3% up to x25 and 0.2% at x100, so preview
// scales the mass by 25 (5x fewer steps).
const std::vector<QualityPreset>& panel_quality_presets() {
  static const std::vector<QualityPreset> presets = {
      {"preview", kDefaultDtSafety, 25.0, "mass x25: 5x fewer steps"},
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
