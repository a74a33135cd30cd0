//===- CachingAnalysis.cpp - Static, cache, uniform, dynamic --------------===//
///
/// \file
/// Classifies a shade function's instructions for a parameter set P (the
/// paper's section 3.2; docs/specialization.md). A backward walk from the
/// return finds what the cache reader needs:
///
/// 1. Seeds: the components of the returned colour that depend on P, and
///    any side effect, are reader-live. A component independent of P is
///    not: the loader writes the whole colour, and the reader leaves that
///    channel as the loader wrote it (a return that is not a chain of
///    insertvalues keeps all three components).
/// 2. For a reader-live instruction, its block must be reached correctly, so
///    every branch controlling the block is reader-live; for a live phi, so
///    is the branch ending each incoming block.
/// 3. Each instruction operand X of a reader-live instruction is
///    - reader-live itself if X depends on P (dynamic) or is uniform (the
///      reader recomputes it once per run; it is never stored per pixel);
///    - otherwise X is independent and varies per pixel: it is cached,
///      unless the reader must recompute it (rematerialized, dynamic) because
///      a) its type is not a scalar number (aggregates, pointers),
///      b) it is a cast of an input the reader can read as cheaply,
///      c) it lies under dependent control and cannot be speculated: safe
///         to execute anywhere (no trap, no memory effect, not a phi) with
///         every operand available at the anchor, the nearest dominator
///         outside dependent control, where the loader then computes it;
///      d) its store point lies in a loop and it is not invariant there
///         (one slot holds one value per pixel).
///    Only operands of reader-live instructions are cached, so cached values
///    are maximal: no subexpression of a cached value is cached unless the
///    reader uses it too (the paper's footnote 1).
/// 5. A cached value that is one cheap operation (no division) of a single
///    varying operand and uniforms is recomputed instead when that operand
///    is cached anyway, or when it takes fewer bytes than all such values
///    that share it (cacheElementBytes): one slot instead of several, for
///    one operation each (Phong on red caches kd*diffuse + ambient +
///    ks*specular once, not times green and blue; a select between
///    constants on a boolean caches the boolean's byte). Two comparisons of
///    a double stay cached, as two one-byte booleans, not the double.
///    More generally, a cached value that a few cheap operations
///    (MaxRecomputeOps) compute from what the reader has anyway (cached or
///    recomputed values, uniforms, constants) is recomputed: its slot goes
///    for no new one. The inlined math library needs this where its exact
///    products are Dekker's (CPUs without FMA): the split of a cached
///    logarithm is three operations on it, not two more slots.
/// 6. What remains: uniform instructions are Uniform, the rest of the
///    independent ones Static (loader only).
///
//===----------------------------------------------------------------------===//

#include "Analysis/CachingAnalysis.h"

#include "llvm/ADT/MapVector.h"
#include "llvm/Analysis/LoopInfo.h"
#include "llvm/Analysis/ValueTracking.h"
#include "llvm/IR/CFG.h"
#include "llvm/IR/Dominators.h"
#include "llvm/IR/InstIterator.h"
#include "llvm/IR/Instructions.h"
#include "llvm/IR/Module.h"
#include "llvm/Support/raw_ostream.h"

using namespace llvm;

namespace shaderjit {

AnalysisKey CachingAnalysis::Key;

const char *cacheClassName(CacheClass C) {
  switch (C) {
  case CacheClass::Static:
    return "static";
  case CacheClass::Cache:
    return "cache";
  case CacheClass::Uniform:
    return "uniform";
  case CacheClass::Dynamic:
    return "dynamic";
  }
  return "?";
}

Type *cacheStorageType(Type *T) {
  return T->isIntegerTy(1) ? Type::getInt8Ty(T->getContext()) : T;
}

unsigned cacheElementBytes(const Instruction &V) {
  return unsigned(V.getModule()->getDataLayout().getTypeStoreSize(
      cacheStorageType(V.getType())));
}

namespace {

bool isCacheableType(const Type *T) {
  return T->isDoubleTy() || T->isFloatTy() ||
         (T->isIntegerTy() && T->getIntegerBitWidth() <= 64);
}

class Classifier {
public:
  Classifier(Function &F, const ParamDependence &Deps,
             const ParamDependence &Varying, const DominatorTree &DT,
             const LoopInfo &LI, CachingInfo &Out,
             DenseSet<const Instruction *> &Live,
             SetVector<Instruction *> &Cache,
             DenseMap<const Instruction *, const char *> &Remat)
      : F(F), Deps(Deps), Varying(Varying), DT(DT), LI(LI), Live(Live),
        Cache(Cache), Remat(Remat) {}

  void run();
  /// Step 1 for the return instruction.
  void seedReturn(ReturnInst *Ret);
  /// Runs the worklist of step 3 to its end.
  void drain();
  Instruction *singleVaryingOperand(Instruction *X) const;
  bool recomputeCone(Instruction *X, SmallVectorImpl<Instruction *> &Cone);

  DenseMap<const Instruction *,
           std::pair<BasicBlock *, SmallVector<Instruction *, 8>>>
      Speculations;
  unsigned Channels = 0;
  SmallVector<Value *, 3> ReturnParts;

private:
  void markLive(Instruction *I) {
    if (Live.insert(I).second)
      Work.push_back(I);
  }
  void markBlock(BasicBlock *BB) {
    if (!LiveBlocks.insert(BB).second)
      return;
    for (const BasicBlock *C : Deps.regions().controllers(BB))
      markLive(const_cast<Instruction *>(C->getTerminator()));
  }
  bool isUniform(const Instruction *I) const {
    return !Deps.isDependent(I) && !Varying.isDependent(I);
  }
  BasicBlock *anchorOf(BasicBlock *BB) const;
  bool speculate(Instruction *I, BasicBlock *Anchor,
                 SetVector<Instruction *> &Chain, unsigned Depth);
  /// Why X cannot be cached, or null if it can.
  const char *cannotCache(Instruction *X);
  void operand(Instruction *X);

  Function &F;
  const ParamDependence &Deps, &Varying;
  const DominatorTree &DT;
  const LoopInfo &LI;
  DenseSet<const Instruction *> &Live;
  SetVector<Instruction *> &Cache;
  DenseMap<const Instruction *, const char *> &Remat;
  SmallPtrSet<BasicBlock *, 32> LiveBlocks;
  SmallVector<Instruction *, 64> Work;
};

BasicBlock *Classifier::anchorOf(BasicBlock *BB) const {
  DomTreeNode *N = DT.getNode(BB);
  while (N && Deps.isControlled(N->getBlock()))
    N = N->getIDom();
  return N ? N->getBlock() : nullptr;
}

bool Classifier::speculate(Instruction *I, BasicBlock *Anchor,
                           SetVector<Instruction *> &Chain, unsigned Depth) {
  if (Chain.contains(I) || DT.dominates(I->getParent(), Anchor))
    return true; // Available at the end of the anchor.
  if (Depth > 64 || isa<PHINode>(I) || Deps.isDependent(I) ||
      !isSafeToSpeculativelyExecute(I) || I->mayReadOrWriteMemory())
    return false;
  for (Value *Op : I->operands())
    if (auto *OpI = dyn_cast<Instruction>(Op))
      if (!speculate(OpI, Anchor, Chain, Depth + 1))
        return false;
  Chain.insert(I);
  return true;
}

const char *Classifier::cannotCache(Instruction *X) {
  if (!isCacheableType(X->getType()))
    return "not a scalar number";
  if (isa<CastInst>(X) && isa<Argument>(X->getOperand(0)))
    return "a cast of an input the reader reads as cheaply";
  BasicBlock *StoreBB = X->getParent();
  SmallVector<Instruction *, 8> Chain;
  if (Deps.isControlled(X->getParent())) {
    BasicBlock *Anchor = anchorOf(X->getParent());
    SetVector<Instruction *> C;
    if (!Anchor || !speculate(X, Anchor, C, 0))
      return "under dependent control and not safe to speculate";
    StoreBB = Anchor;
    Chain.assign(C.begin(), C.end());
  }
  if (Loop *L = LI.getLoopFor(StoreBB)) {
    while (L->getParentLoop())
      L = L->getParentLoop();
    SmallVector<Instruction *, 8> Roots = Chain;
    if (Roots.empty())
      Roots.push_back(X);
    for (Instruction *R : Roots)
      for (Value *Op : R->operands())
        if (auto *OpI = dyn_cast<Instruction>(Op))
          if (L->contains(OpI->getParent()) && !llvm::is_contained(Chain, OpI))
            return "varies across iterations of a loop";
    if (isa<PHINode>(X) && L->contains(X->getParent()))
      return "varies across iterations of a loop";
  }
  if (!Chain.empty())
    Speculations[X] = {StoreBB, std::move(Chain)};
  return nullptr;
}

void Classifier::operand(Instruction *X) {
  if (Live.contains(X) || Cache.contains(X))
    return;
  if (Deps.isDependent(X) || isUniform(X))
    return markLive(X);
  if (const char *Why = cannotCache(X)) {
    Remat[X] = Why;
    return markLive(X);
  }
  Cache.insert(X);
  markBlock(X->getParent()); // The reader loads it where it was defined.
}

/// A cheap instruction whose only varying operand is another instruction
/// (the rest uniform or constant): the reader recomputes it from that
/// operand for the cost of one load.
Instruction *Classifier::singleVaryingOperand(Instruction *X) const {
  if (!(isa<BinaryOperator>(X) || isa<UnaryOperator>(X) || isa<CmpInst>(X) ||
        isa<CastInst>(X) || isa<SelectInst>(X)) ||
      isa<PossiblyExactOperator>(X) || X->getOpcode() == Instruction::FDiv ||
      X->getOpcode() == Instruction::FRem)
    return nullptr;
  Instruction *Only = nullptr;
  for (Value *Op : X->operands()) {
    if (isa<Constant>(Op))
      continue;
    if (isa<Argument>(Op)) {
      if (Varying.isDependent(Op))
        return nullptr; // a per-pixel input: rule b's business
      continue;         // a uniform input
    }
    auto *OpI = dyn_cast<Instruction>(Op);
    if (!OpI)
      return nullptr;
    if (isUniform(OpI))
      continue;
    if (Only || Deps.isDependent(OpI))
      return nullptr;
    Only = OpI;
  }
  return Only;
}

/// The most cheap operations step 5 recomputes to save a slot.
constexpr unsigned MaxRecomputeOps = 4;

bool isCheapOperation(const Instruction *I) {
  if (isa<UnaryOperator>(I) || isa<CmpInst>(I) || isa<CastInst>(I) ||
      isa<SelectInst>(I))
    return true;
  if (!isa<BinaryOperator>(I))
    return false;
  switch (I->getOpcode()) {
  case Instruction::FDiv:
  case Instruction::FRem:
  case Instruction::SDiv:
  case Instruction::UDiv:
  case Instruction::SRem:
  case Instruction::URem:
    return false;
  default:
    return true;
  }
}

/// Step 5, general form: collects into Cone the independent instructions
/// (X first) that compute X from values the reader has anyway; false if
/// that takes more than MaxRecomputeOps cheap operations.
bool Classifier::recomputeCone(Instruction *X,
                               SmallVectorImpl<Instruction *> &Cone) {
  SmallVector<Instruction *, 8> Work = {X};
  while (!Work.empty()) {
    Instruction *I = Work.pop_back_val();
    if (llvm::is_contained(Cone, I))
      continue;
    if (!isCheapOperation(I) || Cone.size() == MaxRecomputeOps)
      return false;
    Cone.push_back(I);
    for (Value *Op : I->operands()) {
      if (isa<Constant>(Op))
        continue;
      if (isa<Argument>(Op)) {
        if (Varying.isDependent(Op))
          return false; // a per-pixel input: rule b's business
        continue;
      }
      auto *OpI = dyn_cast<Instruction>(Op);
      if (!OpI)
        return false;
      if (isUniform(OpI) || (OpI != X && Cache.contains(OpI)) ||
          (Live.contains(OpI) && !Deps.isDependent(OpI)))
        continue;
      if (Deps.isDependent(OpI))
        return false;
      Work.push_back(OpI);
    }
  }
  return true;
}

void Classifier::drain() {
  while (!Work.empty()) {
    Instruction *I = Work.pop_back_val();
    markBlock(I->getParent());
    if (auto *Phi = dyn_cast<PHINode>(I))
      for (BasicBlock *P : Phi->blocks()) {
        markBlock(P);
        if (P->getTerminator()->getNumSuccessors() > 1)
          markLive(P->getTerminator());
      }
    for (Value *Op : I->operands())
      if (auto *X = dyn_cast<Instruction>(Op))
        operand(X);
  }
}

void Classifier::seedReturn(ReturnInst *Ret) {
  Value *Colour = Ret->getReturnValue();
  auto *STy = Colour ? dyn_cast<StructType>(Colour->getType()) : nullptr;
  unsigned N = STy ? STy->getNumElements() : 0;
  SmallVector<Value *, 3> Parts(N, nullptr);
  Value *Agg = Colour;
  while (auto *IV = dyn_cast_or_null<InsertValueInst>(Agg)) {
    if (IV->getNumIndices() != 1)
      break;
    Value *&Part = Parts[IV->getIndices()[0]];
    if (!Part)
      Part = IV->getInsertedValueOperand(); // the last insert wins
    Agg = IV->getAggregateOperand();
  }
  if (auto *Base = dyn_cast_or_null<Constant>(Agg))
    for (unsigned K = 0; K < N; ++K)
      if (!Parts[K])
        Parts[K] = Base->getAggregateElement(K);
  if (!STy || llvm::is_contained(Parts, nullptr)) {
    // Not decomposable: the reader computes and writes the whole colour
    // (a scalar result counts as one channel).
    Channels = STy ? (1u << N) - 1 : 1;
    return markLive(Ret);
  }
  Live.insert(Ret);
  markBlock(Ret->getParent());
  for (unsigned K = 0; K < N; ++K) {
    if (!Deps.isDependent(Parts[K]))
      continue;
    Channels |= 1u << K;
    if (auto *I = dyn_cast<Instruction>(Parts[K]))
      markLive(I);
  }
  ReturnParts = std::move(Parts);
}

void Classifier::run() {
  // The reader produces the dependent part of the colour and performs every
  // side effect (any that survives canonicalization is dependent, so the
  // loader has none).
  for (Instruction &I : instructions(F))
    if (auto *Ret = dyn_cast<ReturnInst>(&I))
      seedReturn(Ret);
    else if (I.mayHaveSideEffects() && !I.isTerminator())
      markLive(&I);
  drain();
  // Step 5: cache an operand instead of the cheap values derived from it
  // when that saves bytes: it is cached anyway, or it is smaller than they
  // are together.
  bool Changed = true;
  while (Changed) {
    Changed = false;
    MapVector<Instruction *, SmallVector<Instruction *, 4>> ByOperand;
    for (Instruction *X : Cache)
      if (Instruction *A = singleVaryingOperand(X))
        ByOperand[A].push_back(X);
    for (auto &[A, Xs] : ByOperand) {
      unsigned XBytes = 0;
      for (Instruction *X : Xs)
        XBytes += cacheElementBytes(*X);
      if (!Cache.contains(A) &&
          (XBytes <= cacheElementBytes(*A) || cannotCache(A)))
        continue;
      for (Instruction *X : Xs) {
        Cache.remove(X);
        Speculations.erase(X);
        Remat[X] = "recomputed from a cached operand";
        markLive(X);
      }
      Changed = true;
    }
    drain();
    // Cached values the reader can recompute from what it has anyway.
    for (Instruction *X :
         SmallVector<Instruction *, 16>(Cache.begin(), Cache.end())) {
      SmallVector<Instruction *, MaxRecomputeOps> Cone;
      if (Speculations.count(X) || !recomputeCone(X, Cone))
        continue;
      Cache.remove(X);
      for (Instruction *C : Cone) {
        Remat[C] = "recomputed from cached operands";
        markLive(C);
      }
      Changed = true;
    }
    drain();
  }
}

} // namespace

CacheClass CachingInfo::classify(const Instruction *I) const {
  if (CacheValues.contains(const_cast<Instruction *>(I)))
    return CacheClass::Cache;
  if (!Deps->isDependent(I) && !Varying->isDependent(I))
    return CacheClass::Uniform;
  if (Deps->isDependent(I) || Rematerialized.contains(I))
    return CacheClass::Dynamic;
  return CacheClass::Static;
}

BasicBlock *CachingInfo::storeBlock(const Instruction *V) const {
  auto It = Speculated.find(V);
  return It == Speculated.end() ? const_cast<BasicBlock *>(V->getParent())
                                : It->second.Anchor;
}

ArrayRef<Instruction *>
CachingInfo::speculationChain(const Instruction *V) const {
  auto It = Speculated.find(V);
  return It == Speculated.end() ? ArrayRef<Instruction *>()
                                : ArrayRef<Instruction *>(It->second.Chain);
}

StringRef CachingInfo::rematerializeReason(const Instruction *I) const {
  auto It = Rematerialized.find(I);
  return It == Rematerialized.end() ? StringRef() : StringRef(It->second);
}

bool CachingInfo::invalidate(Function &F, const PreservedAnalyses &PA,
                             FunctionAnalysisManager::Invalidator &Inv) {
  auto PAC = PA.getChecker<CachingAnalysis>();
  return (!PAC.preserved() && !PAC.preservedSet<AllAnalysesOn<Function>>()) ||
         Inv.invalidate<DependenceAnalysis>(F, PA) ||
         Inv.invalidate<VaryingAnalysis>(F, PA);
}

void CachingInfo::print(raw_ostream &OS, const Function &F) const {
  OS << "Caching for function '" << F.getName() << "':\n";
  OS << "reader channels:";
  for (unsigned K = 0; K < 3; ++K)
    if (ReaderChannels & (1u << K))
      OS << " " << "rgb"[K];
  OS << (ReaderChannels ? "\n" : " none\n");
  for (const BasicBlock &BB : F) {
    OS << BB.getName() << ":\n";
    for (const Instruction &I : BB) {
      OS << "  ";
      OS.indent(0) << cacheClassName(classify(&I));
      OS.indent(8 - strlen(cacheClassName(classify(&I))));
      OS << (Live.contains(&I) ? "R " : "  ");
      I.print(OS);
      if (isSpeculated(&I))
        OS << "  ; speculated into %" << storeBlock(&I)->getName();
      if (auto Why = rematerializeReason(&I); !Why.empty())
        OS << "  ; recomputed: " << Why;
      OS << "\n";
    }
  }
}

CachingInfo CachingAnalysis::run(Function &F, FunctionAnalysisManager &FAM) {
  CachingInfo CI;
  CI.Deps = &FAM.getResult<DependenceAnalysis>(F);
  CI.Varying = &FAM.getResult<VaryingAnalysis>(F);
  auto &DT = FAM.getResult<DominatorTreeAnalysis>(F);
  auto &LI = FAM.getResult<LoopAnalysis>(F);
  Classifier C(F, *CI.Deps, *CI.Varying, DT, LI, CI, CI.Live, CI.CacheValues,
               CI.Rematerialized);
  C.run();
  CI.ReaderChannels = C.Channels;
  CI.ReturnParts = C.ReturnParts;
  for (auto &[V, S] : C.Speculations)
    if (CI.CacheValues.contains(const_cast<Instruction *>(V)))
      CI.Speculated[V] = {S.first, S.second};
  return CI;
}

PreservedAnalyses
CachingAnalysisPrinterPass::run(Function &F, FunctionAnalysisManager &FAM) {
  FAM.getResult<CachingAnalysis>(F).print(OS, F);
  return PreservedAnalyses::all();
}

} // namespace shaderjit
