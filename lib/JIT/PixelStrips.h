//===- JIT/PixelStrips.h - Vectorizing around uniform loops -----*- C++ -*-===//
///
/// \file
/// The loop vectorizer vectorizes innermost loops only, so a pixel loop whose
/// shader has a loop of its own (Texture's fractal sum) runs as scalar code.
/// When every such loop's control is the same for all pixels, the pixel
/// loop can instead walk strips of pixels: the uniform control flow runs
/// once per strip, and each stretch of per-pixel work between two uniform
/// branches becomes an innermost loop over the strip's lanes, which the
/// vectorizer takes. Per-pixel values that cross from one lane loop into
/// another go through per-lane slot arrays (docs/runtime.md).
///
//===----------------------------------------------------------------------===//
#ifndef SHADERJIT_JIT_PIXELSTRIPS_H
#define SHADERJIT_JIT_PIXELSTRIPS_H

#include "llvm/ADT/SmallPtrSet.h"
#include "llvm/IR/PassManager.h"

namespace llvm {
class BasicBlock;
class BranchInst;
class PHINode;
class Value;
} // namespace llvm

namespace shaderjit {

/// Pixels per strip: a multiple of every vector width, small enough that
/// the slot arrays stay in the first-level cache.
constexpr unsigned StripWidth = 64;

/// What stripMinePixelLoop made.
struct PixelStrips {
  /// The pixels of the current strip (i64, 1 to StripWidth), defined in
  /// the pixel loop's header: a shader loop's iteration runs for this many
  /// pixels at once.
  llvm::Value *Lanes = nullptr;
  /// The headers of the lane loops (not the shader's loops).
  llvm::SmallPtrSet<llvm::BasicBlock *, 16> LaneLoops;
};

/// Asks the loop vectorizer to fold the tail of the loop whose latch is
/// Latch into masked vector iterations instead of a scalar remainder loop:
/// with the math library inlined, a remainder would be a second copy of
/// the whole shader. The pixel loop and the lane loops use it.
void foldTailWhenVectorized(llvm::BranchInst &Latch);

/// Rewrites the pixel loop whose index is Index (stepping by one, exiting
/// at Latch on `Index + 1 < End`) to walk strips of StripWidth pixels, if
/// it contains a loop and every loop's control is uniform. Returns false
/// when it does not apply: no inner loop, a loop whose trip count varies
/// per pixel, a loop entered under a per-pixel branch, memory the loop both
/// reads and writes, or a local array. The loop may then have had edges into
/// its phis' blocks split; it computes what it did.
bool stripMinePixelLoop(llvm::PHINode &Index, llvm::BranchInst &Latch,
                        PixelStrips &Out);

/// stripMinePixelLoop on each outermost loop of a function that steps
/// like a kernel's pixel loop, for opt (`-passes=shaderjit-pixel-strips`).
struct PixelStripsPass : llvm::PassInfoMixin<PixelStripsPass> {
  llvm::PreservedAnalyses run(llvm::Function &F,
                              llvm::FunctionAnalysisManager &AM);
};

} // namespace shaderjit

#endif // SHADERJIT_JIT_PIXELSTRIPS_H
