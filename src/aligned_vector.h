// Arrays that the passes stream with vector loads, allocated on a cache line (64 bytes), so that
// eight doubles from an index that is a multiple of eight lie in one line rather than across two.
// glibc's malloc aligns to 16 bytes (a large block starts 16 bytes into its pages): three in four
// of the leapfrog's and the kernel's vector loads and stores straddled two lines. Aligned, the
// dense panel's step 2-3% faster and the 1e6 panel's 3% (docs/benchmarks.md, session 20).
#pragma once

#include <cstddef>
#include <new>
#include <vector>

namespace rolldem {

inline constexpr std::size_t kCacheLine = 64;  // bytes

template <typename T>
struct CacheLineAllocator {
  using value_type = T;
  CacheLineAllocator() = default;
  template <typename U>
  CacheLineAllocator(const CacheLineAllocator<U>&) {}
  T* allocate(std::size_t n) {
    return static_cast<T*>(::operator new(n * sizeof(T), std::align_val_t(kCacheLine)));
  }
  void deallocate(T* p, std::size_t) { ::operator delete(p, std::align_val_t(kCacheLine)); }
  template <typename U>
  bool operator==(const CacheLineAllocator<U>&) const {
    return true;
  }
};

template <typename T>
using AlignedVector = std::vector<T, CacheLineAllocator<T>>;

}  // namespace rolldem
