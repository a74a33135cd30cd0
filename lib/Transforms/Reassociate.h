//===- Transforms/Reassociate.h - Grouping independent terms ----*- C++ -*-===//
///
/// \file
/// Opt-in reassociation for the cache (the paper's section 3.4, future
/// work; KernelConfig::Reassociate). Not exact: floating-point sums and
/// products are evaluated in another order, so the split's images differ
/// from the original's in the last bits.
///
//===----------------------------------------------------------------------===//
#ifndef SHADERJIT_TRANSFORMS_REASSOCIATE_H
#define SHADERJIT_TRANSFORMS_REASSOCIATE_H

#include "llvm/IR/PassManager.h"

namespace shaderjit {

/// Rewrites every tree of fadd, and every tree of fmul, that mixes terms
/// dependent on the parameter set with two or more independent ones, so
/// that the independent terms are combined first, into one value the
/// caching analysis can cache: `(kd*d + ambient) + ks*s` on `ambient`
/// becomes `(kd*d + ks*s) + ambient`. F changes only if that makes its
/// cache smaller; returns whether it did (F's analyses are then
/// invalidated).
bool reassociateForCaching(llvm::Function &F,
                           llvm::FunctionAnalysisManager &FAM);

} // namespace shaderjit

#endif // SHADERJIT_TRANSFORMS_REASSOCIATE_H
