// Arrays that the passes stream with vector loads, allocated on a cache line (64 bytes), so that
// eight doubles from an index that is a multiple of eight lie in one line rather than across two.
// glibc's malloc aligns to 16 bytes (a large block starts 16 bytes into its pages): three in four
// of the leapfrog's and the kernel's vector loads and stores straddled two lines. Aligned, the
// dense panel's step 1-3% faster, the 1e6 panel's within the noise (docs/benchmarks.md,
// session 20).
#pragma once

#include <cstddef>
#include <new>
#include <vector>

namespace rolldem {

inline constexpr std::size_t kCacheLine = 64;  // bytes

// Blocks from kPagesFrom bytes on are whole pages of their own (mmap), given back to the system
// when freed (munmap). Taken from glibc's heap by its aligned operator new, they left the heap
// 12 MB larger in some runs of the 1e6 panel than in others (368 against 355 B/grain resident;
// the same run with and without `--threads 1` given; glibc's own blocks 355 always): the holes
// that aligned blocks leave in the heap depend on every allocation before them
// (docs/benchmarks.md, session 20).
inline constexpr std::size_t kPagesFrom = std::size_t{1} << 20;  // bytes
void* allocate_pages(std::size_t bytes);                         // throws std::bad_alloc
void free_pages(void* block, std::size_t bytes) noexcept;

template <typename T>
struct CacheLineAllocator {
  using value_type = T;
  CacheLineAllocator() = default;
  template <typename U>
  CacheLineAllocator(const CacheLineAllocator<U>&) {}
  T* allocate(std::size_t n) {
    const std::size_t bytes = n * sizeof(T);
    if (bytes >= kPagesFrom) return static_cast<T*>(allocate_pages(bytes));
    return static_cast<T*>(::operator new(bytes, std::align_val_t(kCacheLine)));
  }
  void deallocate(T* p, std::size_t n) noexcept {
    const std::size_t bytes = n * sizeof(T);
    if (bytes >= kPagesFrom)
      free_pages(p, bytes);
    else
      ::operator delete(p, std::align_val_t(kCacheLine));
  }
  template <typename U>
  bool operator==(const CacheLineAllocator<U>&) const {
    return true;
  }
};

template <typename T>
using AlignedVector = std::vector<T, CacheLineAllocator<T>>;

}  // namespace rolldem
