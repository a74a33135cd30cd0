//===- Analysis/ControlRegions.h - What each branch controls ----*- C++ -*-===//
///
/// \file
/// For every block ending in a multi-way branch B: its immediate
/// post-dominator IPD(B), the blocks it controls (reachable from its
/// successors without passing IPD(B) or B itself) and the joins where its
/// paths meet (blocks reached from two different successors, IPD(B)
/// included). A value's phi at such a join selects by B's direction; a block
/// in the region runs or not by B's direction. B is its own join when two of
/// its successors lead back to it around a loop.
///
//===----------------------------------------------------------------------===//
#ifndef SHADERJIT_ANALYSIS_CONTROLREGIONS_H
#define SHADERJIT_ANALYSIS_CONTROLREGIONS_H

#include "llvm/ADT/DenseMap.h"
#include "llvm/ADT/SmallPtrSet.h"
#include "llvm/ADT/SmallVector.h"
#include "llvm/IR/PassManager.h"

namespace llvm {
class BasicBlock;
class Function;
class LoopInfo;
class PHINode;
class PostDominatorTree;
} // namespace llvm

namespace shaderjit {

struct BranchRegion {
  const llvm::BasicBlock *Branch = nullptr;
  /// Null when the branch's paths never meet again (they reach no common
  /// block before the function's end, e.g. an endless loop on one side).
  const llvm::BasicBlock *IPD = nullptr;
  llvm::SmallPtrSet<const llvm::BasicBlock *, 16> Blocks;
  llvm::SmallPtrSet<const llvm::BasicBlock *, 8> Joins;
  /// For each join, the edges into it with the successor walk that took each.
  llvm::DenseMap<
      const llvm::BasicBlock *,
      llvm::SmallVector<std::pair<const llvm::BasicBlock *, unsigned>, 4>>
      JoinEdges;
};

class ControlRegions {
public:
  ControlRegions(const llvm::Function &F, const llvm::PostDominatorTree &PDT,
                 const llvm::LoopInfo &LI);

  /// Does Phi, in a join of R, select by R's branch (its incoming values
  /// are not all one value)?
  static bool selectsByBranch(const llvm::PHINode &Phi, const BranchRegion &R);

  /// The region of the branch ending BranchBlock, or null for a block with
  /// fewer than two distinct successors.
  const BranchRegion *regionOf(const llvm::BasicBlock *BranchBlock) const;
  /// Branch blocks whose region contains BB.
  llvm::ArrayRef<const llvm::BasicBlock *>
  controllers(const llvm::BasicBlock *BB) const;
  /// Branch blocks of which BB is a join.
  llvm::ArrayRef<const llvm::BasicBlock *>
  joinsOf(const llvm::BasicBlock *BB) const;

  bool invalidate(llvm::Function &, const llvm::PreservedAnalyses &PA,
                  llvm::FunctionAnalysisManager::Invalidator &);

private:
  llvm::DenseMap<const llvm::BasicBlock *, BranchRegion> Regions;
  llvm::DenseMap<const llvm::BasicBlock *,
                 llvm::SmallVector<const llvm::BasicBlock *, 4>>
      Controllers, Joins;
};

/// One ControlRegions per function, shared by the dependence analyses.
class ControlRegionsAnalysis
    : public llvm::AnalysisInfoMixin<ControlRegionsAnalysis> {
  friend llvm::AnalysisInfoMixin<ControlRegionsAnalysis>;
  static llvm::AnalysisKey Key;

public:
  using Result = ControlRegions;
  Result run(llvm::Function &F, llvm::FunctionAnalysisManager &FAM);
};

} // namespace shaderjit

#endif
