//===- JIT/SharedDivisors.h - One division per divisor ----------*- C++ -*-===//
///
/// \file
/// A normalized vector divides three components by one length, and the
/// divider, not the multipliers, then bounds a shading kernel. Where the CPU
/// has fused multiply-adds, divisions of several numerators by one divisor
/// d share it: 1 / d is divided once, and each a / d is refined from
/// a * (1 / d) by fused multiply-adds to the correctly rounded quotient, so
/// that the bits are the division's. The refinement is proven for operands
/// in a range with no overflow or underflow; a vector with any lane outside
/// it takes the divisions as written (docs/runtime.md, "Divisions").
///
//===----------------------------------------------------------------------===//
#ifndef SHADERJIT_JIT_SHAREDDIVISORS_H
#define SHADERJIT_JIT_SHAREDDIVISORS_H

#include "llvm/IR/PassManager.h"

namespace shaderjit {

/// Rewrites F's divisions that share a divisor, if F's target has fused
/// multiply-adds ("+fma" in its "target-features"); returns whether it
/// changed F. Only where a static estimate finds the divider the bound,
/// and, unless ShortBlocks, only in long blocks. Runs after the
/// optimization pipeline, on vector code: the refinement's fallback is a
/// branch, which the loop vectorizer would if-convert into both paths.
bool shareDivisors(llvm::Function &F, bool ShortBlocks = false);

/// shareDivisors as a pass, for opt (`-passes=shaderjit-shared-divisors`,
/// or `shaderjit-shared-divisors<short-blocks>` for blocks of any length).
struct SharedDivisorsPass : llvm::PassInfoMixin<SharedDivisorsPass> {
  bool ShortBlocks = false;
  llvm::PreservedAnalyses run(llvm::Function &F,
                              llvm::FunctionAnalysisManager &AM);
};

} // namespace shaderjit

#endif // SHADERJIT_JIT_SHAREDDIVISORS_H
