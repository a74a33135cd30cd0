//===- ControlRegions.cpp - What each branch controls ---------------------===//
///
/// \file
/// For each block B with two or more distinct successors S1..Sn:
/// 1. IPD(B) from the post-dominator tree (null below the virtual root).
/// 2. Reach(Si): a walk from Si that neither enters B nor leaves IPD(B).
/// 3. The region is the union of the Reach sets without IPD(B); a join is a
///    block in two or more of them.
/// Shaders are small, so the quadratic walk is cheaper than building
/// control-dependence graphs.
///
//===----------------------------------------------------------------------===//

#include "Analysis/ControlRegions.h"

#include "llvm/ADT/SetVector.h"
#include "llvm/Analysis/PostDominators.h"
#include "llvm/IR/CFG.h"
#include "llvm/IR/Function.h"

using namespace llvm;

namespace shaderjit {

ControlRegions::ControlRegions(const Function &F,
                               const PostDominatorTree &PDT) {
  for (const BasicBlock &BB : F) {
    SmallSetVector<const BasicBlock *, 4> Succs;
    for (const BasicBlock *S : successors(&BB))
      Succs.insert(S);
    if (Succs.size() < 2)
      continue;
    BranchRegion R;
    R.Branch = &BB;
    if (const DomTreeNode *N = PDT.getNode(&BB))
      if (const DomTreeNode *Idom = N->getIDom())
        R.IPD = Idom->getBlock();
    DenseMap<const BasicBlock *, unsigned> ReachCount;
    for (const BasicBlock *S : Succs) {
      SmallPtrSet<const BasicBlock *, 16> Seen;
      SmallVector<const BasicBlock *, 16> Work = {S};
      while (!Work.empty()) {
        const BasicBlock *X = Work.pop_back_val();
        if (X == &BB || !Seen.insert(X).second)
          continue;
        if (X == R.IPD)
          continue;
        for (const BasicBlock *Y : successors(X))
          Work.push_back(Y);
      }
      for (const BasicBlock *X : Seen) {
        ++ReachCount[X];
        if (X != R.IPD)
          R.Blocks.insert(X);
      }
    }
    for (auto &[X, Count] : ReachCount)
      if (Count >= 2)
        R.Joins.insert(X);
    for (const BasicBlock *X : R.Blocks)
      Controllers[X].push_back(&BB);
    for (const BasicBlock *X : R.Joins)
      Joins[X].push_back(&BB);
    Regions[&BB] = std::move(R);
  }
}

const BranchRegion *
ControlRegions::regionOf(const BasicBlock *BranchBlock) const {
  auto It = Regions.find(BranchBlock);
  return It == Regions.end() ? nullptr : &It->second;
}

ArrayRef<const BasicBlock *>
ControlRegions::controllers(const BasicBlock *BB) const {
  auto It = Controllers.find(BB);
  return It == Controllers.end() ? ArrayRef<const BasicBlock *>()
                                 : ArrayRef<const BasicBlock *>(It->second);
}

ArrayRef<const BasicBlock *>
ControlRegions::joinsOf(const BasicBlock *BB) const {
  auto It = Joins.find(BB);
  return It == Joins.end() ? ArrayRef<const BasicBlock *>()
                           : ArrayRef<const BasicBlock *>(It->second);
}

} // namespace shaderjit
