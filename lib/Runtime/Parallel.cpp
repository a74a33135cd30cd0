//===- Parallel.cpp - Run a kernel over a span in chunks ------------------===//

#include "Runtime/Parallel.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <xmmintrin.h>

namespace shaderjit {

namespace {

/// Runs one chunk under IEEE's default floating-point environment: round to
/// nearest, subnormals kept (no flush-to-zero, no denormals-are-zero). A
/// thread's MXCSR is whatever its last user left there (in the test suite,
/// pool threads came back from the renderer's work flushing subnormals),
/// and kernels must give the same bits on every thread.
void runChunk(KernelFn Fn, KernelArgs *Args, int64_t Begin, int64_t End) {
  constexpr unsigned IEEEDefault = 0x1f80; // every exception masked
  unsigned Saved = _mm_getcsr();
  if (Saved != IEEEDefault)
    _mm_setcsr(IEEEDefault);
  Fn(Args, Begin, End);
  if (Saved != IEEEDefault)
    _mm_setcsr(Saved);
}

} // namespace

bool runParallel(KernelFn Fn, KernelArgs Args, size_t N) {
  constexpr size_t Grain = 4096;
  int32_t Stopped = 0;
  Args.Status = &Stopped;
  if (N <= Grain) {
    if (N)
      runChunk(Fn, &Args, 0, int64_t(N));
    return Stopped == 0;
  }
  tbb::parallel_for(tbb::blocked_range<size_t>(0, N, Grain),
                    [&](const tbb::blocked_range<size_t> &R) {
                      // After one chunk hit the budget, the rest would too.
                      if (__atomic_load_n(&Stopped, __ATOMIC_RELAXED))
                        return;
                      runChunk(Fn, &Args, int64_t(R.begin()), int64_t(R.end()));
                    });
  return Stopped == 0;
}

} // namespace shaderjit
