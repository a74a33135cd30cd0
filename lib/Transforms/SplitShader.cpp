//===- SplitShader.cpp - Loader/reader splitting --------------------------===//
///
/// \file
/// Splits a classified shade function (CachingAnalysis) into a cache loader
/// and a cache reader, the paper's Figures 5 and 6 on SSA:
///
/// Loader (Figure 5, plus the colour):
/// 1. Clone F with (ptr %planes, i64 %pixel) appended.
/// 2. Store each cached value into its plane right after its definition;
///    a value speculated out of dependent control is cloned, with the chain
///    of operands it needs, at the end of its anchor block and stored there.
/// 3. Keep everything else: the loader also returns the whole colour for
///    its values, so the first frame after a selection needs no reader run,
///    and the colour channels that do not depend on P are written once.
///
/// Reader (Figure 6):
/// 1. Clone F likewise, and return only the colour components that depend
///    on P (the others poison: the kernel does not store them).
/// 2. Replace each cached value by a load from its plane at the same place,
///    so loads happen on the paths where the loader stored.
/// 3. Replace every branch the reader does not need (one controlling no
///    reader-live code) by a jump to its post-dominator.
/// 4. Delete everything that is not reader-live: static values and unused
///    uniform ones.
///
/// Both functions are verified; any failure is returned as an error, and
/// the caller then keeps the unspecialized shader, which is always correct.
///
//===----------------------------------------------------------------------===//

#include "Transforms/SplitShader.h"
#include "Analysis/CachingAnalysis.h"
#include "Support/ShadeABI.h"

#include "llvm/Analysis/LoopInfo.h"
#include "llvm/IR/CFG.h"
#include "llvm/IR/Dominators.h"
#include "llvm/IR/IRBuilder.h"
#include "llvm/IR/InstIterator.h"
#include "llvm/IR/Instructions.h"
#include "llvm/IR/IntrinsicInst.h"
#include "llvm/IR/Module.h"
#include "llvm/IR/Verifier.h"
#include "llvm/Support/raw_ostream.h"
#include "llvm/Transforms/Utils/Cloning.h"
#include "llvm/Transforms/Utils/Local.h"
#include "llvm/Transforms/Utils/ValueMapper.h"

#include <cmath>
#include <optional>

using namespace llvm;

namespace shaderjit {

namespace {

Error splitError(const Twine &Msg) {
  return createStringError(inconvertibleErrorCode(), Msg);
}

/// A clone of F with the plane arguments appended, and the map back.
struct Clone {
  Function *NF = nullptr;
  ValueToValueMapTy VMap;
  DenseMap<const Value *, const Value *> Orig;

  template <typename T> T *get(const T *V) {
    return cast<T>(VMap[const_cast<T *>(V)]);
  }
  const Value *orig(const Value *V) const { return Orig.lookup(V); }
  Argument *planes() { return NF->getArg(NF->arg_size() - 2); }
  Argument *pixel() { return NF->getArg(NF->arg_size() - 1); }
};

void cloneWithPlanes(Function &F, const Twine &Name, Clone &C) {
  LLVMContext &Ctx = F.getContext();
  SmallVector<Type *, 80> Tys(F.getFunctionType()->params());
  Tys.push_back(PointerType::getUnqual(Ctx));
  Tys.push_back(Type::getInt64Ty(Ctx));
  C.NF = Function::Create(FunctionType::get(F.getReturnType(), Tys, false),
                          GlobalValue::InternalLinkage, Name, F.getParent());
  for (Argument &A : F.args()) {
    C.VMap[&A] = C.NF->getArg(A.getArgNo());
    C.NF->getArg(A.getArgNo())->setName(A.getName());
  }
  C.planes()->setName("planes");
  C.pixel()->setName("pixel");
  SmallVector<ReturnInst *, 2> Returns;
  CloneFunctionInto(C.NF, &F, C.VMap, CloneFunctionChangeType::LocalChangesOnly,
                    Returns);
  // CloneFunctionInto copied F's external linkage attributes.
  C.NF->setLinkage(GlobalValue::InternalLinkage);
  C.NF->setDSOLocal(true);
  for (auto It = C.VMap.begin(), E = C.VMap.end(); It != E; ++It)
    C.Orig[It->second] = It->first;
}

/// The address of pixel %pixel in plane Plane.
Value *planeAddress(IRBuilder<> &B, Clone &C, unsigned Plane, Type *ElemTy) {
  Type *Ptr = PointerType::getUnqual(B.getContext());
  // No !invariant.load: the kernel fills the plane table in its own entry
  // block, and a load marked invariant may be hoisted above those stores
  // (when two plane loads merged into one through a select of their
  // addresses, SROA could no longer promote the table, and the reader read
  // it before it was written).
  Value *Base =
      B.CreateLoad(Ptr, B.CreateConstInBoundsGEP1_64(Ptr, C.planes(), Plane),
                   "plane" + Twine(Plane));
  return B.CreateInBoundsGEP(ElemTy, Base, C.pixel());
}

BasicBlock *uniqueReturnBlock(Function &F) {
  BasicBlock *Ret = nullptr;
  for (BasicBlock &BB : F)
    if (isa<ReturnInst>(BB.getTerminator())) {
      if (Ret)
        return nullptr;
      Ret = &BB;
    }
  return Ret;
}

/// Replaces BB's terminator by a jump to Target. Phis of Target that gain BB
/// as a predecessor get poison from it where MayBePoison allows; a phi that
/// must have a value gets the one value all its entries have (a join of the
/// skipped arms that does not depend on the branch), if that is available
/// at the end of BB.
Error skipRegion(BasicBlock *BB, BasicBlock *Target,
                 function_ref<bool(PHINode *)> MayBePoison) {
  Instruction *T = BB->getTerminator();
  SmallPtrSet<BasicBlock *, 4> Succs;
  for (BasicBlock *S : successors(BB))
    Succs.insert(S);
  bool WasPred = Succs.contains(Target);
  SmallDenseMap<PHINode *, Value *, 4> OnNewEdge;
  std::optional<DominatorTree> DT; // only for the rare phi that needs it
  for (PHINode &Phi : Target->phis()) {
    if (WasPred || MayBePoison(&Phi))
      continue;
    Value *V = Phi.hasConstantValue();
    bool Available = V && !isa<UndefValue>(V);
    if (auto *I = dyn_cast_or_null<Instruction>(V); I && Available) {
      if (!DT)
        DT.emplace(*BB->getParent());
      Available = DT->dominates(I, T);
    }
    if (!Available)
      return splitError("a value needed after a skipped branch has no "
                        "definition on the skipping edge");
    OnNewEdge[&Phi] = V;
  }
  // Once per edge: a switch may reach one block by several cases, and each
  // call removes one phi entry.
  for (BasicBlock *S : successors(BB))
    if (S != Target)
      S->removePredecessor(BB, /*KeepOneInputPHIs=*/true);
  for (PHINode &Phi : Target->phis()) {
    if (WasPred) {
      // Keep a single entry for the one remaining edge.
      Value *V = Phi.getIncomingValueForBlock(BB);
      while (Phi.getBasicBlockIndex(BB) >= 0)
        Phi.removeIncomingValue(BB, /*DeletePHIIfEmpty=*/false);
      Phi.addIncoming(V, BB);
    } else {
      Value *V = OnNewEdge.lookup(&Phi);
      Phi.addIncoming(V ? V : PoisonValue::get(Phi.getType()), BB);
    }
  }
  BranchInst::Create(Target, T->getIterator());
  T->eraseFromParent();
  return Error::success();
}

/// Erases instructions Keep rejects, after replacing their uses by poison.
void eraseUnless(Function &F, function_ref<bool(Instruction &)> Keep) {
  SmallVector<Instruction *, 64> Dead;
  for (Instruction &I : instructions(F))
    if (!I.isTerminator() && !Keep(I))
      Dead.push_back(&I);
  for (Instruction *I : Dead)
    I->replaceAllUsesWith(PoisonValue::get(I->getType()));
  for (Instruction *I : Dead)
    I->eraseFromParent();
}

void cleanUp(Function &F) {
  removeUnreachableBlocks(F);
  bool Changed = true;
  while (Changed) {
    Changed = false;
    SmallVector<Instruction *, 32> Dead;
    for (Instruction &I : instructions(F))
      if (isInstructionTriviallyDead(&I))
        Dead.push_back(&I);
    for (Instruction *I : Dead)
      I->eraseFromParent();
    Changed = !Dead.empty();
  }
}

Error verify(Function &F, StringRef What) {
  std::string Msg;
  raw_string_ostream OS(Msg);
  if (verifyFunction(F, &OS))
    return splitError("the " + What + " does not verify: " + OS.str());
  return Error::success();
}

/// Erases a half-built clone unless released: a failed split leaves F's
/// module as it found it.
struct CloneGuard {
  Function *NF;
  ~CloneGuard() {
    if (NF)
      NF->eraseFromParent();
  }
  Function *release() {
    Function *R = NF;
    NF = nullptr;
    return R;
  }
};

Expected<Function *> buildLoader(Function &F, const CachingInfo &CI,
                                 const CacheLayout &Layout, const Twine &Name) {
  Clone C;
  cloneWithPlanes(F, Name, C);
  CloneGuard Guard{C.NF};
  IRBuilder<> B(F.getContext());
  for (Instruction *V : CI.cacheValues()) {
    unsigned Plane = Layout.PlaneOf.lookup(V);
    Type *Elem = cacheStorageType(V->getType());
    Value *Stored;
    if (CI.isSpeculated(V)) {
      BasicBlock *Anchor = C.get(CI.storeBlock(V));
      B.SetInsertPoint(Anchor->getTerminator());
      ValueToValueMapTy Spec;
      for (Instruction *I : CI.speculationChain(V)) {
        Instruction *Copy = C.get(I)->clone();
        RemapInstruction(Copy, Spec,
                         RF_IgnoreMissingLocals | RF_NoModuleLevelChanges);
        B.Insert(Copy, I->getName() + ".spec");
        Spec[C.get(I)] = Copy;
      }
      Stored = Spec[C.get(V)];
    } else {
      Instruction *VC = C.get(V);
      if (isa<PHINode>(VC))
        B.SetInsertPoint(VC->getParent(),
                         VC->getParent()->getFirstInsertionPt());
      else
        B.SetInsertPoint(VC->getNextNode());
      Stored = VC;
    }
    if (Elem != V->getType())
      Stored = B.CreateZExt(Stored, Elem);
    B.CreateStore(Stored, planeAddress(B, C, Plane, Elem));
  }
  if (Error E = verify(*C.NF, "cache loader"))
    return std::move(E);
  return Guard.release();
}

/// Reader step 1: the return gets a fresh insertvalue chain of the
/// dependent components only, so the independent ones are dead.
void returnDependentChannels(const CachingInfo &CI, Clone &C) {
  ArrayRef<Value *> Parts = CI.returnComponents();
  if (Parts.empty())
    return; // not decomposable: the reader returns the whole colour
  for (BasicBlock &BB : *C.NF) {
    auto *Ret = dyn_cast<ReturnInst>(BB.getTerminator());
    if (!Ret)
      continue;
    IRBuilder<> B(Ret);
    Value *Colour = PoisonValue::get(Ret->getReturnValue()->getType());
    for (unsigned K = 0; K < Parts.size(); ++K)
      if (CI.readerChannels() & (1u << K))
        Colour = B.CreateInsertValue(Colour, C.VMap[Parts[K]], K);
    Ret->setOperand(0, Colour);
  }
}

Expected<Function *> buildReader(Function &F, const CachingInfo &CI,
                                 const CacheLayout &Layout, const Twine &Name) {
  const ParamDependence &Deps = CI.dependence();
  Clone C;
  cloneWithPlanes(F, Name, C);
  CloneGuard Guard{C.NF};
  returnDependentChannels(CI, C);
  IRBuilder<> B(F.getContext());
  for (Instruction *V : CI.cacheValues()) {
    Instruction *VC = C.get(V);
    unsigned Plane = Layout.PlaneOf.lookup(V);
    Type *Elem = cacheStorageType(V->getType());
    if (isa<PHINode>(VC))
      B.SetInsertPoint(VC->getParent(), VC->getParent()->getFirstInsertionPt());
    else
      B.SetInsertPoint(VC);
    Value *L = B.CreateLoad(Elem, planeAddress(B, C, Plane, Elem),
                            V->getName() + ".cached");
    if (Elem != V->getType())
      L = B.CreateTrunc(L, V->getType());
    VC->replaceAllUsesWith(L);
    C.Orig.erase(VC);
    VC->eraseFromParent();
  }

  BasicBlock *Exit = uniqueReturnBlock(*C.NF);
  if (!Exit)
    return splitError("the shade function has several returns");
  for (BasicBlock &BB : F) {
    const BranchRegion *R = Deps.regions().regionOf(&BB);
    if (!R || CI.isReaderLive(BB.getTerminator()))
      continue;
    BasicBlock *Target = R->IPD ? C.get(R->IPD) : Exit;
    if (Error E = skipRegion(C.get(&BB), Target, [&](PHINode *Phi) {
          const Value *O = C.orig(Phi);
          return !O || !CI.isReaderLive(cast<Instruction>(O));
        }))
      return std::move(E);
  }
  eraseUnless(*C.NF, [&](Instruction &I) {
    const Value *O = C.orig(&I);
    return !O || CI.isReaderLive(cast<Instruction>(O));
  });
  cleanUp(*C.NF);
  if (Error E = verify(*C.NF, "cache reader"))
    return std::move(E);
  return Guard.release();
}

} // namespace

Expected<SplitResult> splitShader(Function &F, FunctionAnalysisManager &FAM,
                                  const Twine &LoaderName,
                                  const Twine &ReaderName) {
  const CachingInfo &CI = FAM.getResult<CachingAnalysis>(F);
  SplitResult R;
  R.Layout = computeCacheLayout(CI);
  Expected<Function *> Loader = buildLoader(F, CI, R.Layout, LoaderName);
  if (!Loader)
    return Loader.takeError();
  Expected<Function *> Reader = buildReader(F, CI, R.Layout, ReaderName);
  if (!Reader) {
    (*Loader)->eraseFromParent();
    return Reader.takeError();
  }
  R.Loader = *Loader;
  R.Reader = *Reader;
  return R;
}

double estimateCost(Function &F) {
  DominatorTree DT(F);
  LoopInfo LI(DT);
  double Cost = 0;
  for (BasicBlock &BB : F) {
    double Weight = std::pow(8.0, LI.getLoopDepth(&BB));
    for (Instruction &I : BB) {
      double C = 1;
      if (auto *II = dyn_cast<IntrinsicInst>(&I)) {
        switch (II->getIntrinsicID()) {
        case Intrinsic::pow:
        case Intrinsic::exp:
        case Intrinsic::exp2:
        case Intrinsic::log:
        case Intrinsic::log2:
        case Intrinsic::log10:
        case Intrinsic::sin:
        case Intrinsic::cos:
          C = 20;
          break;
        case Intrinsic::sqrt:
          C = 8;
          break;
        default:
          C = 2;
          break;
        }
      } else if (auto *CB = dyn_cast<CallBase>(&I)) {
        // A filtered texture lookup costs hundreds of arithmetic operations.
        Function *Callee = CB->getCalledFunction();
        C = Callee && Callee->getName() == shadeabi::TextureLookup ? 200 : 20;
      } else if (I.getOpcode() == Instruction::FDiv ||
                 I.getOpcode() == Instruction::FRem ||
                 I.getOpcode() == Instruction::SDiv ||
                 I.getOpcode() == Instruction::UDiv ||
                 I.getOpcode() == Instruction::SRem ||
                 I.getOpcode() == Instruction::URem) {
        C = 8;
      } else if (isa<PHINode>(I) || isa<BranchInst>(I) ||
                 isa<InsertValueInst>(I) || isa<GetElementPtrInst>(I)) {
        C = 0.5;
      }
      Cost += C * Weight;
    }
  }
  return Cost;
}

PreservedAnalyses SplitShaderPass::run(Module &M, ModuleAnalysisManager &MAM) {
  auto &FAM = MAM.getResult<FunctionAnalysisManagerModuleProxy>(M).getManager();
  // The shade functions first: splitting adds functions to M.
  SmallVector<Function *, 4> Shaders;
  for (Function &F : M)
    if (llvm::any_of(F.args(), [&](const Argument &A) {
          return F.getAttributes().hasParamAttr(A.getArgNo(),
                                                shadeabi::DependentAttr);
        }))
      Shaders.push_back(&F);
  bool Changed = false;
  for (Function *F : Shaders) {
    Expected<SplitResult> R = splitShader(*F, FAM, F->getName() + ".loader",
                                          F->getName() + ".reader");
    if (!R) {
      errs() << "shaderjit-split: " << F->getName() << ": "
             << toString(R.takeError()) << "\n";
      continue;
    }
    Changed = true;
  }
  if (!Changed)
    return PreservedAnalyses::all();
  // The shaders themselves are untouched; the module has new functions.
  PreservedAnalyses PA;
  PA.preserveSet<AllAnalysesOn<Function>>();
  PA.preserve<FunctionAnalysisManagerModuleProxy>();
  return PA;
}

} // namespace shaderjit
