// FNV-1a over the bytes of values: equal digests mean equal bits (+0 and -0 apart, NaNs' payloads
// too). The state digests of the tests (tests/state_digest.h) and rolldem-bench.
#pragma once

#include <cstdint>
#include <cstring>
#include <vector>

namespace rolldem {

class BitDigest {
 public:
  template <typename T>
  void add(const T& value) {
    unsigned char bytes[sizeof(T)];
    std::memcpy(bytes, &value, sizeof(T));
    for (unsigned char b : bytes) hash_ = (hash_ ^ b) * 0x100000001b3ull;
  }
  // The count, then each value.
  template <typename T, typename Allocator>
  void add_all(const std::vector<T, Allocator>& values) {
    add(values.size());
    for (const T& v : values) add(v);
  }
  std::uint64_t value() const { return hash_; }

 private:
  std::uint64_t hash_ = 0xcbf29ce484222325ull;
};

}  // namespace rolldem
