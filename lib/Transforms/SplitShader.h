//===- Transforms/SplitShader.h - Loader/reader splitting -------*- C++ -*-===//
///
/// \file
/// The splitting transformation of the paper's section 3.3 (Figures 5-6) on
/// SSA: from a shade function whose parameter-set arguments carry
/// "shaderjit.dependent", derive a cache loader and a cache reader with the
/// shade signature followed by (ptr %planes, i64 %pixel).
///
//===----------------------------------------------------------------------===//
#ifndef SHADERJIT_TRANSFORMS_SPLITSHADER_H
#define SHADERJIT_TRANSFORMS_SPLITSHADER_H

#include "Transforms/CacheLayout.h"

#include "llvm/IR/PassManager.h"
#include "llvm/Support/Error.h"

namespace shaderjit {

struct SplitResult {
  llvm::Function *Loader = nullptr;
  llvm::Function *Reader = nullptr;
  CacheLayout Layout;
};

/// Builds F's loader and reader next to it in F's module. On error nothing
/// usable was built and the caller falls back to the unspecialized shader.
llvm::Expected<SplitResult> splitShader(llvm::Function &F,
                                        llvm::FunctionAnalysisManager &FAM,
                                        const llvm::Twine &LoaderName,
                                        const llvm::Twine &ReaderName);

/// A static estimate of one call's cost, for choosing between a reader and
/// the original: instructions weighted by kind (math calls and divisions
/// dear, the rest one each), those in loops counted as if each loop ran
/// eight times.
double estimateCost(llvm::Function &F);

/// `shaderjit-split`: adds `<F>.loader` and `<F>.reader` for every function
/// with a "shaderjit.dependent" argument. A module pass: it adds functions.
class SplitShaderPass : public llvm::PassInfoMixin<SplitShaderPass> {
public:
  llvm::PreservedAnalyses run(llvm::Module &M,
                              llvm::ModuleAnalysisManager &MAM);
};

} // namespace shaderjit

#endif
