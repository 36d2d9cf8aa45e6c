// The grains' records (grain_records.h): every build writes each grain of its range as x, y, vx,
// vy, omega, r, 0, 0 and leaves the others alone; records pay only where measured.
#include "grain_records.h"

#include <gtest/gtest.h>

#include <cstring>
#include <utility>
#include <vector>

#include "state_digest.h"

using namespace rolldem;
using rolldem::testing_support::bits;

TEST(GrainRecords, EveryBuildWritesItsRangeFieldByFieldAndNothingElse) {
  constexpr std::size_t kGrains = 37;
  std::vector<double> x, y, vx, vy, omega, r;
  for (std::size_t i = 0; i < kGrains; ++i) {
    x.push_back(0.01 * i + 0.001);
    y.push_back(-0.02 * i);
    vx.push_back(1.0 + i);
    vy.push_back(-3.0 * i - 0.5);
    omega.push_back(100.0 - 7.0 * i);
    r.push_back(0.005 + 1e-5 * i);
  }
  const GrainFields fields{x.data(), y.data(), vx.data(), vy.data(), omega.data(), r.data()};
  const double untouched = -12345.678;
  int levels_run = 0;
  for (SimdLevel level : {SimdLevel::baseline, SimdLevel::avx2, SimdLevel::avx512}) {
    if (!simd_level_supported(level)) continue;
    ++levels_run;
    SCOPED_TRACE(simd_level_name(level));
    // Ranges within a group of eight, across several, from and to its edges, empty.
    for (auto [begin, end] : {std::pair<std::size_t, std::size_t>{0, kGrains},
                              {0, 8},
                              {8, 24},
                              {3, 29},
                              {5, 6},
                              {9, 15},
                              {30, kGrains},
                              {12, 12}}) {
      SCOPED_TRACE(std::to_string(begin) + " to " + std::to_string(end));
      std::vector<double> records(kGrainRecordDoubles * kGrains, untouched);
      write_grain_records(level, fields, begin, end, records.data());
      for (std::size_t i = 0; i < kGrains; ++i) {
        const double* record = records.data() + kGrainRecordDoubles * i;
        if (i < begin || i >= end) {
          for (std::size_t k = 0; k < kGrainRecordDoubles; ++k)
            EXPECT_EQ(record[k], untouched) << "grain " << i << " slot " << k;
          continue;
        }
        const double want[kGrainRecordDoubles] = {x[i],     y[i], vx[i], vy[i],
                                                  omega[i], r[i], 0.0,   0.0};
        for (std::size_t k = 0; k < kGrainRecordDoubles; ++k)
          EXPECT_EQ(bits(record[k]), bits(want[k])) << "grain " << i << " slot " << k;
      }
    }
  }
  EXPECT_GE(levels_run, 1);
}

TEST(GrainRecords, PayOnlyForTheAvx512KernelUpToTheirSize) {
  EXPECT_FALSE(grain_records_pay(SimdLevel::scalar, 1000));
  EXPECT_FALSE(grain_records_pay(SimdLevel::baseline, 1000));
  EXPECT_FALSE(grain_records_pay(SimdLevel::avx2, 1000));
  EXPECT_TRUE(grain_records_pay(SimdLevel::avx512, 1000));
  EXPECT_TRUE(grain_records_pay(SimdLevel::avx512, kGrainRecordsUpTo));
  EXPECT_FALSE(grain_records_pay(SimdLevel::avx512, kGrainRecordsUpTo + 1));
  EXPECT_EQ(grain_records_pay(SimdLevel::best, 1000),
            resolve_simd_level(SimdLevel::best) == SimdLevel::avx512);
}
