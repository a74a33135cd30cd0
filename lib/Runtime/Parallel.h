//===- Runtime/Parallel.h - Run a kernel over a span in chunks --*- C++ -*-===//
///
/// \file
/// The parallel driver: splits [0, N) into chunks and runs a kernel on each
/// with TBB. Chunks are large enough that a vectorized loop amortizes the
/// call, small enough that both cores stay busy on small objects.
///
//===----------------------------------------------------------------------===//
#ifndef SHADERJIT_RUNTIME_PARALLEL_H
#define SHADERJIT_RUNTIME_PARALLEL_H

#include "JIT/Kernel.h"

#include <cstddef>

namespace shaderjit {

/// Runs Fn(&Args, B, E) over disjoint chunks covering [0, N). Returns false
/// when a chunk ran past its iteration budget; the remaining chunks are then
/// skipped.
bool runParallel(KernelFn Fn, KernelArgs Args, size_t N);

} // namespace shaderjit

#endif // SHADERJIT_RUNTIME_PARALLEL_H
