//===- Parallel.cpp - Run a kernel over a span in chunks ------------------===//

#include "Runtime/Parallel.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

namespace shaderjit {

void runParallel(KernelFn Fn, const KernelArgs &Args, size_t N) {
  constexpr size_t Grain = 4096;
  if (N <= Grain) {
    if (N)
      Fn(&Args, 0, int64_t(N));
    return;
  }
  tbb::parallel_for(tbb::blocked_range<size_t>(0, N, Grain),
                    [&](const tbb::blocked_range<size_t> &R) {
                      Fn(&Args, int64_t(R.begin()), int64_t(R.end()));
                    });
}

} // namespace shaderjit
