// Vectors of hundreds of megabytes made once per block (the least-squares
// fit's sums and weights at 10^7 points): glibc maps each above 32 MB
// afresh and the kernel faults it in 4 KB pages, which took 15-27 % of a
// block's decode (docs/BENCHMARKS.md). On Linux such a buffer asks for
// transparent huge pages (madvise, Debian's default mode), 512 times fewer
// faults; elsewhere it is a plain allocation.
#pragma once

#include <cstddef>
#include <cstdlib>
#include <new>
#include <vector>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace animgc
{

/// The huge page size the buffers are aligned to and rounded up to.
constexpr std::size_t HugePageBytes = std::size_t(1) << 21;
/// Below this a buffer is an ordinary allocation (the rounding would waste too much).
constexpr std::size_t LargeBufferBytes = 2 * HugePageBytes;

/// Whether a buffer of this size is aligned and marked for huge pages.
constexpr bool OnHugePages(std::size_t bytes)
{
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  return bytes >= LargeBufferBytes;
#else
  (void)bytes;
  return false;
#endif
}

template <typename T>
struct LargeBufferAllocator
{
  using value_type = T;
  LargeBufferAllocator() = default;
  template <typename U>
  LargeBufferAllocator(const LargeBufferAllocator<U>&) noexcept
  {
  }

  T* allocate(std::size_t n)
  {
    if (n > static_cast<std::size_t>(-1) / sizeof(T) - HugePageBytes)
    {
      throw std::bad_array_new_length();
    }
    const std::size_t bytes = n * sizeof(T);
    if (!OnHugePages(bytes))
    {
      return std::allocator<T>().allocate(n);
    }
    const std::size_t rounded = (bytes + HugePageBytes - 1) / HugePageBytes * HugePageBytes;
    void* p = std::aligned_alloc(HugePageBytes, rounded);
    if (!p)
    {
      throw std::bad_alloc();
    }
#if defined(__linux__) && defined(MADV_HUGEPAGE)
    // A hint: without huge pages the buffer works as before.
    (void)madvise(p, rounded, MADV_HUGEPAGE);
#endif
    return static_cast<T*>(p);
  }

  void deallocate(T* p, std::size_t n) noexcept
  {
    if (OnHugePages(n * sizeof(T)))
    {
      std::free(p);
      return;
    }
    std::allocator<T>().deallocate(p, n);
  }

  template <typename U>
  bool operator==(const LargeBufferAllocator<U>&) const noexcept
  {
    return true;
  }
  template <typename U>
  bool operator!=(const LargeBufferAllocator<U>&) const noexcept
  {
    return false;
  }
};

template <typename T>
using LargeVector = std::vector<T, LargeBufferAllocator<T>>;

} // namespace animgc
