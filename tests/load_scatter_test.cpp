// The force pass's plain scatter (load_scatter.h), every build against the loads added one by
// one in store order, bit for bit: batches of every length up to 16, A runs that carry across
// batches, apart lanes, B grains hit twice in a batch, -0 and +0 loads.
#include "load_scatter.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "state_digest.h"

using namespace rolldem;
using rolldem::testing_support::bits;

namespace {

constexpr std::size_t kGrains = 64;

// A store's worth of keys sorted by A, B > A, with runs of one to four contacts a grain and B
// often the same grain for neighbouring contacts.
std::vector<PairKey> sorted_keys(std::mt19937_64& rng, std::size_t count) {
  std::vector<PairKey> keys;
  std::uint32_t a = 0;
  while (keys.size() < count && a + 1 < kGrains) {
    const int run = 1 + static_cast<int>(rng() % 4);
    for (int k = 0; k < run && keys.size() < count; ++k) {
      const std::uint32_t b = a + 1 + static_cast<std::uint32_t>(rng() % 6);
      if (b < kGrains) keys.push_back({a, b});
    }
    ++a;
  }
  return keys;
}

double random_load(std::mt19937_64& rng) {
  switch (rng() % 8) {
    case 0:
      return -0.0;
    case 1:
      return 0.0;
    default:
      return std::uniform_real_distribution<double>(-1.0, 1.0)(rng);
  }
}

// The loads one by one in store order: A's and B's onto their records (A's as the force
// pass's own scatter holds them: in registers while A stays, the same additions in order).
void one_by_one(const std::vector<PairKey>& keys, const std::vector<ContactBatch>& batches,
                bool with_apart, std::vector<double>& records) {
  for (std::size_t c = 0; c < keys.size(); ++c) {
    const ContactBatch& lanes = batches[c / ContactBatch::kLanes];
    const std::size_t s = c % ContactBatch::kLanes;
    const bool closed = !with_apart || lanes.status[s] == ContactBatch::fast;
    const double on_a[3] = {lanes.fa_x[s], lanes.fa_y[s], lanes.moment_a[s]};
    const double on_b[3] = {lanes.fb_x[s], lanes.fb_y[s], lanes.moment_b[s]};
    for (int k = 0; k < 3; ++k) {
      records[4 * keys[c].a + k] += closed ? on_a[k] : 0.0;
      records[4 * keys[c].b + k] += closed ? on_b[k] : 0.0;
    }
  }
}

}  // namespace

TEST(LoadScatter, EveryBuildAddsTheLoadsInStoreOrderBitForBit) {
  std::mt19937_64 rng(5);
  int compared = 0;
  for (bool with_apart : {false, true})
    for (std::size_t count : {1u, 3u, 15u, 16u, 17u, 40u, 100u}) {
      const std::vector<PairKey> keys = sorted_keys(rng, count);
      std::vector<ContactBatch> batches((keys.size() + 15) / 16);
      std::size_t apart = 0;
      for (ContactBatch& b : batches)
        for (std::size_t s = 0; s < ContactBatch::kLanes; ++s) {
          b.status[s] = with_apart && rng() % 3 == 0 ? ContactBatch::apart : ContactBatch::fast;
          apart += b.status[s] == ContactBatch::apart;
          b.sliding[s] = static_cast<std::int64_t>(rng() % 2);
          for (double* f : {b.fa_x, b.fa_y, b.moment_a, b.fb_x, b.fb_y, b.moment_b})
            f[s] = random_load(rng);
        }
      if (with_apart) {
        ASSERT_GT(apart, 0u);
      }
      std::vector<double> start(4 * kGrains, 0.0);
      for (std::size_t i = 0; i < kGrains; ++i)
        for (int k = 0; k < 3; ++k) start[4 * i + k] = i % 3 == 0 ? 0.0 : random_load(rng);
      std::vector<double> want = start;
      one_by_one(keys, batches, with_apart, want);
      std::size_t want_active = 0, want_sliding = 0;
      for (std::size_t c = 0; c < keys.size(); ++c) {
        const ContactBatch& b = batches[c / 16];
        const bool closed = b.status[c % 16] == ContactBatch::fast;
        want_active += closed;
        want_sliding += closed ? b.sliding[c % 16] : 0;
      }
      for (SimdLevel level : {SimdLevel::baseline, SimdLevel::avx2, SimdLevel::avx512}) {
        if (!simd_level_supported(level)) continue;
        SCOPED_TRACE(std::string(simd_level_name(level)) + ", " + std::to_string(keys.size()) +
                     " contacts" + (with_apart ? ", apart lanes" : ""));
        const PlainScatter scatter = plain_scatter(level, with_apart);
        std::vector<double> got = start;
        HeldLoads held;  // carried from batch to batch, as the force pass carries it
        ScatterCounts counts;
        for (std::size_t batch = 0; batch < batches.size(); ++batch) {
          const std::size_t n = std::min<std::size_t>(16, keys.size() - 16 * batch);
          const ScatterCounts c =
              scatter(keys.data() + 16 * batch, n, batches[batch], got.data(), held);
          counts.active += c.active;
          counts.sliding += c.sliding;
        }
        ASSERT_NE(held.grain, HeldLoads::kNone);
        for (int k = 0; k < 4; ++k) got[4 * held.grain + k] = held.sums[k];  // the last A's
        for (std::size_t e = 0; e < got.size(); ++e)
          ASSERT_EQ(bits(got[e]), bits(want[e])) << "grain " << e / 4 << " slot " << e % 4;
        EXPECT_EQ(counts.active, want_active);
        EXPECT_EQ(counts.sliding, want_sliding);
        ++compared;
      }
    }
  EXPECT_GE(compared, 14);
}
