// SimdLevel (simd_level.h): which instruction-set build runs. `best` resolves to the widest this
// CPU has, except that two lanes do not pay (the scalar path then); `scalar` runs the baseline
// build of the loops other than the force pass.
#include "simd_level.h"

#include <gtest/gtest.h>

#include <set>
#include <string>

using namespace rolldem;

TEST(SimdLevel, BestIsTheWidestBuildThisCpuRunsAndTheOthersStayAsGiven) {
  const SimdLevel best = resolve_simd_level(SimdLevel::best);
  const SimdLevel want = simd_level_supported(SimdLevel::avx512) ? SimdLevel::avx512
                         : simd_level_supported(SimdLevel::avx2) ? SimdLevel::avx2
                                                                 : SimdLevel::scalar;
  EXPECT_EQ(best, want);
  EXPECT_TRUE(simd_level_supported(best));
  for (SimdLevel level :
       {SimdLevel::scalar, SimdLevel::baseline, SimdLevel::avx2, SimdLevel::avx512})
    EXPECT_EQ(resolve_simd_level(level), level) << simd_level_name(level);
  for (SimdLevel level : {SimdLevel::best, SimdLevel::scalar, SimdLevel::baseline})
    EXPECT_TRUE(simd_level_supported(level)) << simd_level_name(level);
  // A CPU with AVX-512 (x86-64-v4) has AVX2 (x86-64-v3).
  if (simd_level_supported(SimdLevel::avx512)) {
    EXPECT_TRUE(simd_level_supported(SimdLevel::avx2));
  }
}

TEST(SimdLevel, BuildForPicksTheLevelsBuildAndTheBaselineForScalar) {
  const int baseline = 1, avx2 = 2, avx512 = 3;
  EXPECT_EQ(build_for(SimdLevel::baseline, baseline, avx2, avx512), baseline);
  EXPECT_EQ(build_for(SimdLevel::scalar, baseline, avx2, avx512), baseline);
  EXPECT_EQ(build_for(SimdLevel::avx2, baseline, avx2, avx512), avx2);
  EXPECT_EQ(build_for(SimdLevel::avx512, baseline, avx2, avx512), avx512);
  const SimdLevel best = resolve_simd_level(SimdLevel::best);
  EXPECT_EQ(build_for(SimdLevel::best, baseline, avx2, avx512),
            build_for(best, baseline, avx2, avx512));
}

TEST(SimdLevel, NamesAreTheCommandLinesWords) {
  std::set<std::string> names;
  for (SimdLevel level : {SimdLevel::best, SimdLevel::scalar, SimdLevel::baseline, SimdLevel::avx2,
                          SimdLevel::avx512})
    names.insert(simd_level_name(level));
  EXPECT_EQ(names, (std::set<std::string>{"best", "scalar", "baseline", "avx2", "avx512"}));
}
