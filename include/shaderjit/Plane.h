//===- shaderjit/Plane.h - Per-pixel planes on large pages ------*- C++ -*-===//
///
/// \file
/// The storage of every per-pixel plane (G-buffers, the pixel spans
/// gathered from them, cache planes, colour planes): a std::vector whose
/// large allocations are aligned to 2 MiB and offered to the kernel as
/// transparent huge pages before they are first touched. A reader streams
/// several such planes at once; on 4 KiB pages each stream crosses a page every
/// 4096 bytes, which costs TLB misses and restarts the hardware prefetchers
/// (docs/runtime.md, "Large pages"). Where the system offers no huge
/// pages, the planes are ordinary memory.
///
//===----------------------------------------------------------------------===//
#ifndef SHADERJIT_PLANE_H
#define SHADERJIT_PLANE_H

#include <cstddef>
#include <memory>
#include <vector>

namespace shaderjit {

/// Allocations of at least this many bytes go on large pages.
constexpr size_t LargePageBytes = size_t(2) << 20;

/// Bytes of at least LargePageBytes, 2 MiB aligned and advised as huge
/// pages; throws std::bad_alloc as operator new does.
void *allocateLargePlane(size_t Bytes);
void freeLargePlane(void *P);

template <typename T> struct PlaneAllocator {
  using value_type = T;
  PlaneAllocator() = default;
  template <typename U> PlaneAllocator(const PlaneAllocator<U> &) {}

  T *allocate(size_t N) {
    size_t Bytes = N * sizeof(T);
    if (Bytes >= LargePageBytes)
      return static_cast<T *>(allocateLargePlane(Bytes));
    return std::allocator<T>().allocate(N);
  }
  void deallocate(T *P, size_t N) {
    if (N * sizeof(T) >= LargePageBytes)
      return freeLargePlane(P);
    std::allocator<T>().deallocate(P, N);
  }
  template <typename U> bool operator==(const PlaneAllocator<U> &) const {
    return true;
  }
  template <typename U> bool operator!=(const PlaneAllocator<U> &) const {
    return false;
  }
};

/// One per-pixel plane.
template <typename T> using Plane = std::vector<T, PlaneAllocator<T>>;

} // namespace shaderjit

#endif // SHADERJIT_PLANE_H
