//===- Parallel.cpp - Run a kernel over a span in chunks ------------------===//

#include "Runtime/Parallel.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

namespace shaderjit {

bool runParallel(KernelFn Fn, KernelArgs Args, size_t N) {
  constexpr size_t Grain = 4096;
  int32_t Stopped = 0;
  Args.Status = &Stopped;
  if (N <= Grain) {
    if (N)
      Fn(&Args, 0, int64_t(N));
    return Stopped == 0;
  }
  tbb::parallel_for(tbb::blocked_range<size_t>(0, N, Grain),
                    [&](const tbb::blocked_range<size_t> &R) {
                      // After one chunk hit the budget, the rest would too.
                      if (__atomic_load_n(&Stopped, __ATOMIC_RELAXED))
                        return;
                      Fn(&Args, int64_t(R.begin()), int64_t(R.end()));
                    });
  return Stopped == 0;
}

} // namespace shaderjit
