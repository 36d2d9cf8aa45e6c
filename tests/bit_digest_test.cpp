// BitDigest (bit_digest.h): FNV-1a 64 over the values' bytes, so that equal digests mean equal
// bits. Checked against the published FNV-1a test vectors and for the distinctions the state
// digests rely on (the sign of zero, a NaN's payload, the count before a list).
#include "bit_digest.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <limits>
#include <vector>

using namespace rolldem;

namespace {

std::uint64_t digest_of_text(const char* text) {
  BitDigest d;
  for (const char* c = text; *c != '\0'; ++c) d.add(static_cast<unsigned char>(*c));
  return d.value();
}

template <typename T>
std::uint64_t digest_of(const T& value) {
  BitDigest d;
  d.add(value);
  return d.value();
}

}  // namespace

TEST(BitDigest, IsFnv1a64OnThePublishedVectors) {
  EXPECT_EQ(BitDigest().value(), 0xcbf29ce484222325ull);  // the offset basis: nothing added
  EXPECT_EQ(digest_of_text("a"), 0xaf63dc4c8601ec8cull);
  EXPECT_EQ(digest_of_text("foobar"), 0x85944171f73967e8ull);
}

TEST(BitDigest, ADoubleIsItsEightBytesInMemoryOrder) {
  const double value = 1.5;
  unsigned char bytes[sizeof value];
  std::memcpy(bytes, &value, sizeof value);
  BitDigest by_bytes;
  for (unsigned char b : bytes) by_bytes.add(b);
  EXPECT_EQ(digest_of(value), by_bytes.value());
}

TEST(BitDigest, TellsApartWhatCompareEqualButDiffersInBits) {
  EXPECT_NE(digest_of(0.0), digest_of(-0.0));
  const double quiet = std::numeric_limits<double>::quiet_NaN();
  std::uint64_t bits;
  std::memcpy(&bits, &quiet, sizeof bits);
  ++bits;  // another payload, still a NaN
  double other;
  std::memcpy(&other, &bits, sizeof other);
  ASSERT_TRUE(other != other);
  EXPECT_NE(digest_of(quiet), digest_of(other));
  EXPECT_EQ(digest_of(quiet), digest_of(std::numeric_limits<double>::quiet_NaN()));
}

TEST(BitDigest, AListIsItsCountThenItsValuesInOrder) {
  const std::vector<double> values = {1.0, 2.0};
  BitDigest listed, by_hand;
  listed.add_all(values);
  by_hand.add(values.size());
  by_hand.add(1.0);
  by_hand.add(2.0);
  EXPECT_EQ(listed.value(), by_hand.value());
  BitDigest swapped;
  swapped.add_all(std::vector<double>{2.0, 1.0});
  EXPECT_NE(listed.value(), swapped.value());
  // The count keeps an empty list from vanishing: [] then [1] is not [1] then [].
  BitDigest empty_first, empty_last;
  empty_first.add_all(std::vector<double>{});
  empty_first.add_all(std::vector<double>{1.0});
  empty_last.add_all(std::vector<double>{1.0});
  empty_last.add_all(std::vector<double>{});
  EXPECT_NE(empty_first.value(), empty_last.value());
}
