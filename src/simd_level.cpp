#include "simd_level.h"

namespace rolldem {

bool simd_level_supported(SimdLevel level) {
  switch (level) {
    case SimdLevel::best:
    case SimdLevel::scalar:
    case SimdLevel::baseline:
      return true;
#ifdef ROLLDEM_X86_BUILDS
    case SimdLevel::avx2:
      return __builtin_cpu_supports("x86-64-v3");
    case SimdLevel::avx512:
      return __builtin_cpu_supports("x86-64-v4");
#else
    case SimdLevel::avx2:
    case SimdLevel::avx512:
      return false;
#endif
  }
  return false;
}

SimdLevel resolve_simd_level(SimdLevel level) {
  if (level != SimdLevel::best) return level;
  if (simd_level_supported(SimdLevel::avx512)) return SimdLevel::avx512;
  if (simd_level_supported(SimdLevel::avx2)) return SimdLevel::avx2;
  // Two lanes a register do not pay for evaluating both sides of every select: the force pass's
  // baseline build ran 1.22x slower than its scalar path on the dense panel (docs/benchmarks.md).
  return SimdLevel::scalar;
}

const char* simd_level_name(SimdLevel level) {
  switch (level) {
    case SimdLevel::best: return "best";
    case SimdLevel::scalar: return "scalar";
    case SimdLevel::baseline: return "baseline";
    case SimdLevel::avx2: return "avx2";
    case SimdLevel::avx512: return "avx512";
  }
  return "?";
}

}  // namespace rolldem
