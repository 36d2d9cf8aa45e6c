// The study's one error measure between two numbers.
#pragma once

#include <cmath>

namespace rolldem {

// |measured - want| / |want| (NaN when measured is; infinite or NaN when want is 0).
inline double relative_error(double measured, double want) {
  return std::abs(measured - want) / std::abs(want);
}

}  // namespace rolldem
