// Which instruction-set build of a vectorized loop runs: the force pass's fast path
// (contact_batch.h), the leapfrog (integrator.h) and the broad phase's box test (broad_phase.h)
// are each compiled for the x86-64 baseline, x86-64-v3 and x86-64-v4 and chosen at run time.
// Every build does the same IEEE operations in the same order (no contraction), so every choice
// gives the same bits; the tests run each one this CPU has.
#pragma once

#include <cstdint>

#if defined(__x86_64__) && defined(__GNUC__)
// This compiler builds the x86-64-v3 and -v4 versions (gnu::target): a function's avx2 and
// avx512 builds are declared with these; elsewhere they are plain copies of the baseline one.
#define ROLLDEM_X86_BUILDS 1
#define ROLLDEM_BUILD_AVX2 [[gnu::target("arch=x86-64-v3")]]
#define ROLLDEM_BUILD_AVX512 [[gnu::target("arch=x86-64-v4")]]
#else
#define ROLLDEM_BUILD_AVX2
#define ROLLDEM_BUILD_AVX512
#endif

namespace rolldem {

enum class SimdLevel : std::uint8_t {
  best,      // the widest this CPU supports: avx512, else avx2, else scalar (faster than baseline)
  scalar,    // the force pass without its fast path (every contact through the scalar law, the
             // reference path); elsewhere the baseline build
  baseline,  // compiled for the x86-64 baseline (SSE2: 2 doubles a register)
  avx2,      // x86-64-v3 (AVX2, 4 doubles)
  avx512,    // x86-64-v4 (AVX-512, 8 doubles)
};

// Whether this CPU (and build) can run `level`; best and scalar always can.
bool simd_level_supported(SimdLevel level);
// `best` resolved for this CPU; other levels unchanged.
SimdLevel resolve_simd_level(SimdLevel level);
const char* simd_level_name(SimdLevel level);

// Which of a function's three builds runs for `level` (best resolved here; scalar: baseline).
template <class Function>
Function build_for(SimdLevel level, Function baseline, Function avx2, Function avx512) {
  switch (resolve_simd_level(level)) {
    case SimdLevel::avx512: return avx512;
    case SimdLevel::avx2: return avx2;
    default: return baseline;
  }
}

}  // namespace rolldem
