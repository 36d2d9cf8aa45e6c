#include "pair_scan.h"

#include <algorithm>
#include <array>
#include <stdexcept>
#include <string>

#if ROLLDEM_X86_BUILDS
#include <immintrin.h>
#endif

namespace rolldem {

namespace {

// Pairs [begin, end) of `keys`: the highest grain they touch; the positions of their wall
// pairs written to `walls` (room for end - begin + 8), their count returned in `wall_count`.
using ScanFn = std::uint32_t (*)(const PairKey*, std::size_t, std::size_t, std::uint32_t*,
                                 std::size_t&);

std::uint32_t scan_one_at_a_time(const PairKey* keys, std::size_t begin, std::size_t end,
                                 std::uint32_t* walls, std::size_t& wall_count) {
  std::uint32_t highest = 0;
  std::size_t count = 0;
  for (std::size_t c = begin; c < end; ++c) {
    const PairKey key = keys[c];
    if (key.is_wall()) walls[count++] = static_cast<std::uint32_t>(c);
    highest = std::max(highest, key.is_wall() ? key.a : key.b);
  }
  wall_count = count;
  return highest;
}

#if ROLLDEM_X86_BUILDS
// Eight keys a vector: A in the low half of each 64-bit lane, B (its wall bit the lane's top
// bit) in the high half. (The maskz forms with all lanes set: GCC 12's plain ones start from
// an undefined vector and warn.) The wall lanes' positions are compressed within a register and stored
// whole (8 entries, those past the count overwritten later): compressing straight to memory is
// microcoded and slow on AMD's cores.
ROLLDEM_BUILD_AVX512 std::uint32_t scan_avx512(const PairKey* keys, std::size_t begin,
                                               std::size_t end, std::uint32_t* walls,
                                               std::size_t& wall_count) {
  const __m512i wall_bit = _mm512_set1_epi64(static_cast<long long>(std::uint64_t{PairKey::wall_bit} << 32));
  const __m512i low_half = _mm512_set1_epi64(0xffffffffll);
  const __m256i eight = _mm256_set1_epi32(8);
  __m256i position = _mm256_add_epi32(_mm256_set1_epi32(static_cast<int>(begin)),
                                      _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7));
  __m512i highest = _mm512_setzero_si512();
  std::size_t count = 0, c = begin;
  for (; c + 8 <= end; c += 8) {
    const __m512i k = _mm512_loadu_si512(keys + c);
    const __mmask8 wall = _mm512_test_epi64_mask(k, wall_bit);
    const __m512i touched = _mm512_mask_blend_epi64(wall, _mm512_maskz_srli_epi64(0xFF, k, 32),
                                                    _mm512_and_si512(k, low_half));
    highest = _mm512_maskz_max_epu64(0xFF, highest, touched);
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(walls + count),
                        _mm256_maskz_compress_epi32(wall, position));
    count += static_cast<std::size_t>(__builtin_popcount(wall));
    position = _mm256_add_epi32(position, eight);
  }
  std::size_t tail_count = 0;
  const std::uint32_t tail = scan_one_at_a_time(keys, c, end, walls + count, tail_count);
  wall_count = count + tail_count;
  std::array<std::uint64_t, 8> lanes;
  _mm512_storeu_si512(lanes.data(), highest);
  return std::max(static_cast<std::uint32_t>(*std::max_element(lanes.begin(), lanes.end())), tail);
}
#else
constexpr ScanFn scan_avx512 = scan_one_at_a_time;  // no x86-64-v4 build elsewhere
#endif

}  // namespace

void scan_pair_runs(SimdLevel level, const PairList& keys, std::size_t run,
                    std::vector<std::uint32_t>& reach, std::vector<std::uint32_t>& walls) {
  const ScanFn scan =
      build_for<ScanFn>(level, scan_one_at_a_time, scan_one_at_a_time, scan_avx512);
  if (run == 0 || run > kMaxRun)
    throw std::invalid_argument("scan_pair_runs: a run of " + std::to_string(run) +
                                " pairs (1 to " + std::to_string(kMaxRun) + ")");
  const std::size_t n = keys.size(), runs = (n + run - 1) / run;
  reach.resize(runs);
  walls.clear();
  std::array<std::uint32_t, kMaxRun + 8> found;  // a run's wall positions
  std::uint32_t reach_so_far = 0;
  for (std::size_t r = 0; r < runs; ++r) {
    std::size_t count = 0;
    const std::uint32_t highest =
        scan(keys.data(), r * run, std::min(n, r * run + run), found.data(), count);
    walls.insert(walls.end(), found.begin(), found.begin() + count);
    reach_so_far = std::max(reach_so_far, highest + 1);
    reach[r] = reach_so_far;
  }
}

}  // namespace rolldem
