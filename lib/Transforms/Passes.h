//===- Transforms/Passes.h - Register shaderjit's passes --------*- C++ -*-===//
///
/// \file
/// Makes the analyses and passes known to a PassBuilder, so pipelines can
/// name them: `print<shaderjit-deps>`, `print<shaderjit-caching>`,
/// `shaderjit-split`, and `require<A>` and `invalidate<A>` for the analyses
/// A = shaderjit-regions, shaderjit-deps, shaderjit-varying,
/// shaderjit-caching.
///
//===----------------------------------------------------------------------===//
#ifndef SHADERJIT_TRANSFORMS_PASSES_H
#define SHADERJIT_TRANSFORMS_PASSES_H

namespace llvm {
class PassBuilder;
} // namespace llvm

namespace shaderjit {

void registerShaderjitPasses(llvm::PassBuilder &PB);

} // namespace shaderjit

#endif
