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
  // The count, then each value (of an array, or of a record field, grain_records.h).
  template <typename Values>
  void add_all(const Values& values) {
    add(values.size());
    for (const auto& v : values) add(v);
  }
  std::uint64_t value() const { return hash_; }

 private:
  std::uint64_t hash_ = 0xcbf29ce484222325ull;
};

}  // namespace rolldem
