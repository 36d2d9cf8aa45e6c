#include "aligned_vector.h"

#include <gtest/gtest.h>

#include <cstdint>

#include "contact_store.h"
#include "grains.h"

namespace rolldem {
namespace {

bool on_a_line(const void* p) { return reinterpret_cast<std::uintptr_t>(p) % kCacheLine == 0; }

TEST(AlignedVector, StartsOnACacheLineAtEverySizeAndAfterGrowing) {
  // 40000 doubles: glibc's mmap range; 200000: whole pages of their own (kPagesFrom).
  for (std::size_t n : {1u, 3u, 8u, 100u, 1000u, 40000u, 200000u}) {
    AlignedVector<double> v(n, 1.0);
    EXPECT_TRUE(on_a_line(v.data())) << n;
    v.resize(3 * n + 1);
    EXPECT_TRUE(on_a_line(v.data())) << 3 * n + 1;
    EXPECT_EQ(v[n - 1], 1.0);
    EXPECT_EQ(v[3 * n], 0.0);
    const AlignedVector<double> copy = v;
    EXPECT_TRUE(on_a_line(copy.data())) << "copy of " << v.size();
    AlignedVector<std::uint8_t> bytes(n);
    EXPECT_TRUE(on_a_line(bytes.data())) << n << " bytes";
  }
}

// The records and arrays the leapfrog, the box test and the kernel load as vectors.
TEST(AlignedVector, TheStreamedArraysOfGrainsAndStoreStartOnALine) {
  Grains g;
  for (int i = 0; i < 37; ++i) g.add({0.01 * i, 0.0}, 0.005, {1.0, 1e-5});
  g.set_external_load(3, {1.0, 0.0}, 0.0);
  // The records (each a line of its own then), the load records (four a line) and the arrays.
  EXPECT_TRUE(on_a_line(g.records.data()));
  EXPECT_TRUE(on_a_line(g.load_records.data()));
  for (const auto* field : {&g.I, &g.fx_ext, &g.fy_ext, &g.moment_ext})
    EXPECT_TRUE(on_a_line(field->data()));
  EXPECT_TRUE(on_a_line(g.held.data()));
  ContactStore store;
  for (std::uint32_t c = 0; c < 37; ++c) {
    store.keys.push_back({c, c + 1});
    store.history.push_back(ContactStore::fresh());
  }
  EXPECT_TRUE(on_a_line(store.keys.data()));
  const ContactHistories& h = store.history;
  for (const auto* field : {&h.f_s, &h.f_r, &h.m_s, &h.u_n_prev})
    EXPECT_TRUE(on_a_line(field->data()));
}

}  // namespace
}  // namespace rolldem
