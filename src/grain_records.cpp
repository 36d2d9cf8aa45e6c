#include "grain_records.h"

#include <algorithm>
#include <cstring>

namespace rolldem {

namespace {

void copy_fields(const GrainFields& f, std::size_t begin, std::size_t end, double* records) {
  for (std::size_t i = begin; i < end; ++i) {
    double* record = records + kGrainRecordDoubles * i;
    record[0] = f.x[i], record[1] = f.y[i], record[2] = f.vx[i], record[3] = f.vy[i];
    record[4] = f.omega[i], record[5] = f.r[i], record[6] = 0.0, record[7] = 0.0;
  }
}

// Grains up to the first multiple of 8 and after the last one field by field; between, eight
// grains at a time: each field's eight values as one vector (two zero ones for the unused
// slots), transposed into eight records.
ROLLDEM_BUILD_AVX512 void write_avx512(const GrainFields& f, std::size_t begin, std::size_t end,
                                       double* records) {
  const std::size_t first_whole = std::min(end, (begin + 7) / 8 * 8);
  copy_fields(f, begin, first_whole, records);
  std::size_t i = first_whole;
  for (; i + 8 <= end; i += 8) {
    EightDoubles fields[8], eight[8];
    std::memcpy(&fields[0], f.x + i, sizeof fields[0]);
    std::memcpy(&fields[1], f.y + i, sizeof fields[1]);
    std::memcpy(&fields[2], f.vx + i, sizeof fields[2]);
    std::memcpy(&fields[3], f.vy + i, sizeof fields[3]);
    std::memcpy(&fields[4], f.omega + i, sizeof fields[4]);
    std::memcpy(&fields[5], f.r + i, sizeof fields[5]);
    fields[6] = EightDoubles{};
    fields[7] = EightDoubles{};
    transpose8(fields, eight);
    for (std::size_t k = 0; k < 8; ++k)
      std::memcpy(records + kGrainRecordDoubles * (i + k), &eight[k], sizeof eight[k]);
  }
  copy_fields(f, i, end, records);
}

}  // namespace

void write_grain_records(SimdLevel level, const GrainFields& fields, std::size_t begin,
                         std::size_t end, double* records) {
  using WriteFn = void (*)(const GrainFields&, std::size_t, std::size_t, double*);
  // Only the AVX-512 kernel reads records: the other builds copy field by field.
  build_for<WriteFn>(level, copy_fields, copy_fields, write_avx512)(fields, begin, end, records);
}

}  // namespace rolldem
