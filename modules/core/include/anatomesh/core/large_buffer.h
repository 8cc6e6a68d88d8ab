// An allocator for the few arrays of tens of megabytes that the simplifier fills once and then
// reads at random (its input samples, their scratch copies, the prepared input triangles), and
// for its collapse queue, which also wants its blocks on cache-line boundaries.
//
// Why: every 4 KB page of fresh memory costs a page fault on first touch, and on this kind of
// virtual machine a fault costs about 4 µs: the frog liver's simplification at 0.1% took 66,000
// faults, 7% of its time (perf, in the kernel's interrupt handling). Blocks from 4 MB up are
// aligned to 2 MB and offered to the kernel for transparent huge pages, which fault once per
// 2 MB. Where the kernel has no huge pages (or not for this process), the advice is ignored and
// the allocator behaves like std::allocator. Smaller blocks go to operator new, aligned to a
// 64-byte cache line (so that a structure laid out in lines, as the collapse queue's four-ary
// heap, stays on them whatever the block's size).
#pragma once

#include <cstddef>
#include <cstdlib>
#include <new>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace anatomesh {

template <class T>
class LargeBufferAllocator {
 public:
  using value_type = T;

  LargeBufferAllocator() noexcept = default;
  template <class U>
  LargeBufferAllocator(const LargeBufferAllocator<U>&) noexcept {}

  T* allocate(std::size_t count) {
    if (count > static_cast<std::size_t>(-1) / sizeof(T)) throw std::bad_array_new_length();
    const std::size_t bytes = count * sizeof(T);
    if (bytes < kLargeBytes) return static_cast<T*>(::operator new(bytes, std::align_val_t(kCacheLine)));
    const std::size_t rounded = (bytes + kHugePage - 1) / kHugePage * kHugePage;
    void* block = std::aligned_alloc(kHugePage, rounded);
    if (block == nullptr) throw std::bad_alloc();
#if defined(__linux__) && defined(MADV_HUGEPAGE)
    madvise(block, rounded, MADV_HUGEPAGE);  // advice only: a refusal changes nothing but speed
#endif
    return static_cast<T*>(block);
  }

  void deallocate(T* pointer, std::size_t count) noexcept {
    if (count * sizeof(T) < kLargeBytes) {
      ::operator delete(pointer, std::align_val_t(kCacheLine));
    } else {
      std::free(pointer);
    }
  }

  template <class U>
  bool operator==(const LargeBufferAllocator<U>&) const noexcept {
    return true;
  }

 private:
  static constexpr std::size_t kCacheLine = 64;
  static constexpr std::size_t kHugePage = std::size_t{2} << 20;
  static constexpr std::size_t kLargeBytes = std::size_t{4} << 20;
};

}  // namespace anatomesh
