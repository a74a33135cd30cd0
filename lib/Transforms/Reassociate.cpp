//===- Reassociate.cpp - Grouping independent terms -----------------------===//
///
/// \file
/// For each root of an expression tree (an fadd or fmul whose value is used
/// other than as an operand of the same operation in its block):
///
/// 1. Collect the tree's leaves through interior nodes of the same opcode
///    in the same block with a single use, keeping their order.
/// 2. Split them into terms that depend on P and terms that do not (uniform
///    terms count as independent: they fold into the cached value).
/// 3. If there are dependent terms and two or more independent ones that
///    vary per pixel (uniforms and constants alone would not save a slot,
///    only bits), and no node of the tree combines the independent terms
///    already, rebuild the tree as
///    (independent terms, left to right) op (dependent terms, left to
///    right) at the root, with the root's flags and location.
/// 4. Keep the result only if the cache layout of the rewritten function is
///    smaller: a regrouping that saves no slot would change bits for
///    nothing (the rewrite runs on a clone, and the clone's body replaces
///    F's only then).
///
//===----------------------------------------------------------------------===//

#include "Transforms/Reassociate.h"
#include "Analysis/CachingAnalysis.h"
#include "Analysis/DependenceAnalysis.h"
#include "Transforms/CacheLayout.h"

#include "llvm/ADT/DenseSet.h"
#include "llvm/IR/IRBuilder.h"
#include "llvm/IR/InstIterator.h"
#include "llvm/IR/Instructions.h"
#include "llvm/Transforms/Utils/Cloning.h"
#include "llvm/Transforms/Utils/Local.h"

using namespace llvm;

namespace shaderjit {

namespace {

bool isAssociative(const Instruction *I) {
  return I->getOpcode() == Instruction::FAdd ||
         I->getOpcode() == Instruction::FMul;
}

/// An operand that continues I's tree rather than being one of its leaves.
Instruction *interior(Value *Op, const Instruction *I) {
  auto *OpI = dyn_cast<Instruction>(Op);
  if (!OpI || OpI->getOpcode() != I->getOpcode() ||
      OpI->getParent() != I->getParent() || !OpI->hasOneUse())
    return nullptr;
  return OpI;
}

bool isRoot(const Instruction *I) {
  if (!isAssociative(I))
    return false;
  if (!I->hasOneUse())
    return true;
  auto *U = cast<Instruction>(*I->user_begin());
  return interior(const_cast<Instruction *>(I), U) == nullptr;
}

struct Tree {
  SmallVector<Value *, 8> Independent, Dependent;
  unsigned Varying = 0; ///< independent terms that vary per pixel
  /// The most independent leaves below one node with no dependent leaf.
  unsigned LargestIndependentNode = 0;
};

/// Steps 1 and 2 below N; returns N's independent leaves, or -1 when N
/// has a dependent one.
int collect(Instruction *N, function_ref<bool(Value *)> IsDependent,
            const ParamDependence &Varying, Tree &T) {
  int Indep = 0;
  for (Value *Op : N->operands()) {
    int Sub;
    if (Instruction *I = interior(Op, N))
      Sub = collect(I, IsDependent, Varying, T);
    else if (IsDependent(Op))
      T.Dependent.push_back(Op), Sub = -1;
    else
      T.Independent.push_back(Op), Sub = 1,
                                   T.Varying += Varying.isDependent(Op);
    Indep = Indep < 0 || Sub < 0 ? -1 : Indep + Sub;
  }
  if (Indep > 0)
    T.LargestIndependentNode =
        std::max(T.LargestIndependentNode, unsigned(Indep));
  return Indep;
}

/// Terms combined left to right with Root's operation; each value built
/// goes into Built when given.
Value *combine(IRBuilder<> &B, Instruction *Root, ArrayRef<Value *> Terms,
               DenseSet<Value *> *Built = nullptr) {
  Value *V = Terms.front();
  for (Value *Term : Terms.drop_front()) {
    V = B.CreateBinOp(Instruction::BinaryOps(Root->getOpcode()), V, Term,
                      Root->getName() + ".ra");
    if (Built)
      Built->insert(V);
  }
  return V;
}

} // namespace

namespace {

/// Steps 1-3 on F.
bool regroup(Function &F, FunctionAnalysisManager &FAM) {
  const ParamDependence &Deps = FAM.getResult<DependenceAnalysis>(F);
  const ParamDependence &Varying = FAM.getResult<VaryingAnalysis>(F);
  SmallVector<Instruction *, 16> Roots;
  for (Instruction &I : instructions(F))
    if (isRoot(&I) && Deps.isDependent(&I))
      Roots.push_back(&I);
  // The analysis does not know the instructions built here: a rebuilt tree
  // may be a leaf of a later one.
  DenseSet<Value *> Rebuilt;
  auto IsDependent = [&](Value *V) {
    return Deps.isDependent(V) || Rebuilt.contains(V);
  };
  bool Changed = false;
  for (Instruction *Root : Roots) {
    Tree T;
    collect(Root, IsDependent, Varying, T);
    // Step 3: mixed, and the independent terms not yet one value.
    if (T.Dependent.empty() || T.Varying < 2 ||
        T.LargestIndependentNode == T.Independent.size())
      continue;
    IRBuilder<> B(Root);
    B.setFastMathFlags(Root->getFastMathFlags());
    B.SetCurrentDebugLocation(Root->getDebugLoc());
    T.Dependent.insert(T.Dependent.begin(), combine(B, Root, T.Independent));
    Value *New = combine(B, Root, T.Dependent, &Rebuilt);
    Root->replaceAllUsesWith(New);
    RecursivelyDeleteTriviallyDeadInstructions(Root);
    Changed = true;
  }
  if (Changed)
    FAM.invalidate(F, PreservedAnalyses::none());
  return Changed;
}

unsigned cacheBytes(Function &F, FunctionAnalysisManager &FAM) {
  return computeCacheLayout(FAM.getResult<CachingAnalysis>(F)).bytesPerPixel();
}

/// Moves Src's body into Dst (same signature) and erases Src.
void replaceBody(Function &Dst, Function &Src) {
  for (BasicBlock &BB : Dst)
    BB.dropAllReferences();
  while (!Dst.empty())
    Dst.begin()->eraseFromParent();
  for (unsigned K = 0; K < Src.arg_size(); ++K)
    Src.getArg(K)->replaceAllUsesWith(Dst.getArg(K));
  Dst.splice(Dst.end(), &Src);
  Src.eraseFromParent();
}

} // namespace

bool reassociateForCaching(Function &F, FunctionAnalysisManager &FAM) {
  ValueToValueMapTy VMap;
  Function *Copy = CloneFunction(&F, VMap);
  bool Smaller =
      regroup(*Copy, FAM) && cacheBytes(*Copy, FAM) < cacheBytes(F, FAM);
  FAM.clear(*Copy, Copy->getName());
  if (!Smaller) {
    Copy->eraseFromParent();
    return false;
  }
  replaceBody(F, *Copy);
  FAM.invalidate(F, PreservedAnalyses::none());
  return true;
}

} // namespace shaderjit
