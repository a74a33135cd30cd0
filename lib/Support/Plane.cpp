//===- Plane.cpp - Per-pixel planes on large pages ------------------------===//

#include "shaderjit/Plane.h"

#include <cstdint>
#include <cstdlib>
#include <new>
#include <sys/mman.h>

namespace shaderjit {

void *allocateLargePlane(size_t Bytes) {
  // aligned_alloc wants a multiple of the alignment; the rounding is under
  // one large page.
  if (Bytes > SIZE_MAX - LargePageBytes)
    throw std::bad_alloc();
  size_t Rounded =
      (Bytes + LargePageBytes - 1) / LargePageBytes * LargePageBytes;
  void *P = std::aligned_alloc(LargePageBytes, Rounded);
  if (!P)
    throw std::bad_alloc();
  // Advice only: without transparent huge pages it fails and the plane
  // keeps ordinary pages.
  (void)madvise(P, Rounded, MADV_HUGEPAGE);
  return P;
}

void freeLargePlane(void *P) { std::free(P); }

} // namespace shaderjit
