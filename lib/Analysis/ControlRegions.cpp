//===- ControlRegions.cpp - What each branch controls ---------------------===//
///
/// \file
/// For each block B with two or more distinct successors S1..Sn:
/// 1. IPD(B) from the post-dominator tree (null below the virtual root).
/// 2. Walk i from Si records the edges it takes; it neither expands B nor
///    goes past IPD(B), except that inside a loop a path from IPD(B) back to
///    B counts: its edge into B belongs to walk i.
/// 3. The region is every block a walk expands but IPD(B); a join is a
///    block entered by two or more walks (B itself when two successors lead
///    back to it on separate back edges). A phi at a join depends on B's
///    direction unless all its incoming values are one value
///    (selectsByBranch).
/// Shaders are small, so the quadratic walk is cheaper than building
/// control-dependence graphs.
///
//===----------------------------------------------------------------------===//

#include "Analysis/ControlRegions.h"

#include "llvm/ADT/SetVector.h"
#include "llvm/Analysis/LoopInfo.h"
#include "llvm/Analysis/PostDominators.h"
#include "llvm/IR/CFG.h"
#include "llvm/IR/Function.h"
#include "llvm/IR/Instructions.h"

using namespace llvm;

namespace shaderjit {

AnalysisKey ControlRegionsAnalysis::Key;

ControlRegions::ControlRegions(const Function &F, const PostDominatorTree &PDT,
                               const LoopInfo &LI) {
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
    const Loop *BranchLoop = LI.getLoopFor(&BB);
    // Edges P -> X traversed by each successor's walk.
    DenseMap<const BasicBlock *,
             SmallVector<std::pair<const BasicBlock *, unsigned>, 4>>
        Edges;
    auto Record = [&](const BasicBlock *X, const BasicBlock *P, unsigned K) {
      auto &E = Edges[X];
      if (!llvm::is_contained(E, std::make_pair(P, K)))
        E.push_back({P, K});
    };
    for (unsigned K = 0; K < Succs.size(); ++K) {
      SmallPtrSet<const BasicBlock *, 16> Expanded;
      SmallVector<std::pair<const BasicBlock *, const BasicBlock *>, 16> Work =
          {{&BB, Succs[K]}};
      while (!Work.empty()) {
        auto [P, X] = Work.pop_back_val();
        Record(X, P, K);
        if (X == &BB || !Expanded.insert(X).second)
          continue;
        if (X == R.IPD) {
          // Around a loop, a path through the post-dominator may come back
          // to B: its edge into B belongs to this walk.
          if (BranchLoop && BranchLoop->contains(X)) {
            SmallPtrSet<const BasicBlock *, 16> Seen = {X};
            SmallVector<const BasicBlock *, 16> Inner = {X};
            while (!Inner.empty()) {
              const BasicBlock *Y = Inner.pop_back_val();
              for (const BasicBlock *Z : successors(Y)) {
                if (Z == &BB)
                  Record(&BB, Y, K);
                else if (BranchLoop->contains(Z) && Seen.insert(Z).second)
                  Inner.push_back(Z);
              }
            }
          }
          continue;
        }
        R.Blocks.insert(X);
        for (const BasicBlock *Y : successors(X))
          Work.push_back({X, Y});
      }
    }
    for (auto &[X, E] : Edges) {
      SmallSetVector<unsigned, 4> Walks;
      for (auto &[P, K] : E)
        Walks.insert(K);
      if (Walks.size() >= 2) {
        R.Joins.insert(X);
        R.JoinEdges[X] = E;
      }
    }
    for (const BasicBlock *X : R.Blocks)
      Controllers[X].push_back(&BB);
    for (const BasicBlock *X : R.Joins)
      Joins[X].push_back(&BB);
    Regions[&BB] = std::move(R);
  }
}

bool ControlRegions::selectsByBranch(const PHINode &Phi,
                                     const BranchRegion &R) {
  // As LLVM's UniformityInfo does: only a phi whose incoming values are all
  // the same value is immune to the branch. (Comparing only the edges of
  // different walks would be more precise for loop headers, whose entry
  // edge no walk takes, but then UniformityInfo could no longer serve as an
  // independent check.)
  if (!R.Joins.contains(Phi.getParent()))
    return false;
  for (const Value *V : Phi.incoming_values())
    if (V != Phi.getIncomingValue(0))
      return true;
  return false;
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

bool ControlRegions::invalidate(Function &, const PreservedAnalyses &PA,
                                FunctionAnalysisManager::Invalidator &) {
  // Regions are blocks and edges: they stay valid while the CFG does.
  auto PAC = PA.getChecker<ControlRegionsAnalysis>();
  return !PAC.preserved() && !PAC.preservedSet<AllAnalysesOn<Function>>() &&
         !PAC.preservedSet<CFGAnalyses>();
}

ControlRegions ControlRegionsAnalysis::run(Function &F,
                                           FunctionAnalysisManager &FAM) {
  return ControlRegions(F, FAM.getResult<PostDominatorTreeAnalysis>(F),
                        FAM.getResult<LoopAnalysis>(F));
}

} // namespace shaderjit
