//===- KernelBuilder.cpp - Wrap a shade body into a pixel loop ------------===//
///
/// \file
/// Builds `void Name(ptr %Args, i64 %Begin, i64 %End)` around a per-pixel
/// body (the original shader, a loader or a reader):
///
/// 1. The entry loads the KernelArgs fields and calls `Name.loop`, whose
///    pointer parameters are all `noalias`: once inlined, the vectorizer
///    knows inputs, cache planes and outputs do not overlap and needs no
///    run-time alias checks.
/// 2. `Name.loop` reads the uniforms (eye, matrices, control parameters)
///    once, before the loop, and passes them to the body as scalars.
/// 3. Each iteration loads the pixel's inputs from the structure-of-arrays
///    span, calls the body (always inlined) and stores the colour channels
///    the kernel writes (a reader only those that depend on P). The body
///    receives the cache planes through a local array of the plane
///    pointers; once it is inlined, its loads of the array become the
///    noalias arguments.
/// 4. Every loop of the shader counts its iterations per chunk; past the
///    budget the kernel reports through KernelArgs::Status and returns.
/// 5. The pixel loop asks the vectorizer to fold its tail into masked
///    vector iterations: with the math library inlined, a scalar remainder
///    loop would be a second copy of the whole shader, generated on every
///    cold specialization.
/// 6. Around a shader loop whose control is the same for every pixel, the
///    pixel loop walks strips of pixels so that the work inside the loop
///    vectorizes too (PixelStrips.h).
/// 7. A vectorized loop whose pixel work is a long chain of arithmetic
///    interleaves vector iterations (KernelOptions::Interleave).
///
//===----------------------------------------------------------------------===//

#include "JIT/JIT.h"
#include "JIT/PixelStrips.h"
#include "Support/ShadeABI.h"

#include "llvm/Analysis/LoopInfo.h"
#include "llvm/IR/Dominators.h"
#include "llvm/IR/IRBuilder.h"
#include "llvm/IR/IntrinsicInst.h"
#include "llvm/IR/Module.h"
#include "llvm/Support/ErrorHandling.h"
#include "llvm/Transforms/Utils/BasicBlockUtils.h"
#include "llvm/Transforms/Utils/Cloning.h"

using namespace llvm;

namespace shaderjit {

namespace {
// KernelArgs field indices.
enum : unsigned {
  FieldI,
  FieldJ,
  FieldDepth,
  FieldNormalX,
  FieldNormalY,
  FieldNormalZ,
  FieldS,
  FieldT,
  FieldDsDx,
  FieldDsDy,
  FieldDtDx,
  FieldDtDy,
  FieldUniforms,
  FieldPlanes,
  FieldR,
  FieldG,
  FieldB,
  FieldStatus,
  NumFields
};
/// Step 4: makes every loop of the shader count its iterations in the
/// chunk; past IterationBudget the kernel sets *Status and returns, so an
/// endless loop cannot hang the host. The pixel loop itself is bounded and
/// not counted, nor are the lane loops of strips; a shader loop in a strip
/// counts one iteration per pixel of the strip.
void addIterationBudget(Function &Loop, BasicBlock *PixelHeader,
                        const PixelStrips &Strips, AllocaInst *Iterations,
                        Argument *Status) {
  DominatorTree DT(Loop);
  LoopInfo LI(DT);
  SmallVector<BasicBlock *, 8> Headers;
  for (llvm::Loop *L : LI.getLoopsInPreorder())
    if (L->getHeader() != PixelHeader &&
        !Strips.LaneLoops.count(L->getHeader()))
      Headers.push_back(L->getHeader());
  LLVMContext &Ctx = Loop.getContext();
  Type *I64 = Type::getInt64Ty(Ctx);
  Value *Step = Strips.Lanes ? Strips.Lanes : ConstantInt::get(I64, 1);
  for (BasicBlock *H : Headers) {
    IRBuilder<> B(&*H->getFirstInsertionPt());
    Value *N = B.CreateAdd(B.CreateLoad(I64, Iterations), Step);
    B.CreateStore(N, Iterations);
    Value *Over = B.CreateICmpUGT(N, ConstantInt::get(I64, IterationBudget));
    Instruction *Then = SplitBlockAndInsertIfThen(Over, &*B.GetInsertPoint(),
                                                  /*Unreachable=*/true);
    B.SetInsertPoint(Then);
    B.CreateStore(ConstantInt::get(Type::getInt32Ty(Ctx), 1), Status);
    B.CreateRetVoid();
    Then->eraseFromParent();
  }
}

/// The body finds its cache planes in the local array of plane pointers.
/// Once it is inlined, its loads of that array become the noalias
/// arguments themselves (SROA would do it later), so that the strips see
/// which plane each access touches.
void forwardPlanePointers(AllocaInst &Planes, Function &Loop,
                          unsigned FirstPlane, unsigned NumPlanes) {
  auto Forward = [&](Value *Ptr, uint64_t K) {
    if (K >= NumPlanes)
      return;
    for (User *U : make_early_inc_range(Ptr->users()))
      if (auto *L = dyn_cast<LoadInst>(U);
          L && L->getPointerOperand() == Ptr && L->getType()->isPointerTy()) {
        L->replaceAllUsesWith(Loop.getArg(FirstPlane + K));
        L->eraseFromParent();
      }
  };
  Forward(&Planes, 0);
  for (User *U : make_early_inc_range(Planes.users())) {
    auto *GEP = dyn_cast<GetElementPtrInst>(U);
    if (!GEP || !GEP->hasAllConstantIndices())
      continue;
    auto Idx = [&](unsigned K) {
      return cast<ConstantInt>(GEP->getOperand(1 + K))->getZExtValue();
    };
    if (GEP->getNumIndices() == 1 && GEP->getSourceElementType()->isPointerTy())
      Forward(GEP, Idx(0));
    else if (GEP->getNumIndices() == 2 && Idx(0) == 0)
      Forward(GEP, Idx(1));
  }
}

/// C's bits, with every NaN replaced by the quiet NaN of sign 0 and payload
/// 0. Where NaNs of different signs or payloads meet in one operation, the
/// result is the first operand's on x86, and LLVM may swap the operands of
/// a commutative operation (IEEE leaves the choice open), so a NaN's bits
/// can differ between an original and its reader; a canonical NaN in the
/// image makes them the same. In integers, so that no floating-point fold
/// can take the select for the identity.
Value *canonicalNaN(IRBuilder<> &B, Value *C) {
  Type *FTy = C->getType();
  Type *ITy = B.getIntNTy(FTy->getPrimitiveSizeInBits());
  Value *QNaN = B.CreateBitCast(ConstantFP::getQNaN(FTy), ITy);
  return B.CreateSelect(B.CreateFCmpUNO(C, C), QNaN, B.CreateBitCast(C, ITy),
                        "colour.bits");
}

/// The floating-point operations in L's blocks.
unsigned countArithmetic(const Loop &L) {
  unsigned N = 0;
  for (const BasicBlock *BB : L.blocks())
    for (const Instruction &I : *BB)
      N += I.getType()->isFPOrFPVectorTy() &&
           (isa<BinaryOperator>(I) || isa<UnaryOperator>(I) ||
            isa<IntrinsicInst>(I));
  return N;
}

} // namespace

/// One pixel's work in a shader that inlines pow is a chain of a few
/// hundred dependent operations, longer than the processor's reordering
/// window holds, so one vector iteration hardly overlaps the next;
/// interleaved iterations give it independent work, and LLVM itself
/// interleaves only small loops. Each copy of the body costs compile time
/// too. An original, compiled once per shader, takes four. A loader and a
/// reader are compiled on every cold specialization, side by side: a
/// reader takes four only while its body is short (four copies of Phong's
/// light readers outgrew the 50 ms budget for one parameter), a loader,
/// which runs once per selection, two. A lane loop runs at most 64 pixels,
/// two iterations of four 8-lane vectors, so it takes two, and none in a
/// loader.
unsigned chooseInterleave(KernelKind Kind, bool LaneLoop, unsigned Arithmetic) {
  if (Arithmetic < HeavyLoopArithmetic)
    return 1;
  if (LaneLoop)
    return Kind == KernelKind::Loader ? 1 : 2;
  switch (Kind) {
  case KernelKind::Original:
    return 4;
  case KernelKind::Reader:
    return Arithmetic <= ReaderFourIterationsArithmetic ? 4 : 2;
  case KernelKind::Loader:
    return 2;
  }
  llvm_unreachable("unknown kernel kind");
}

namespace {

/// Step 7: the interleave count of every pixel and lane loop.
void setInterleaving(Function &F, KernelKind Kind, const PixelStrips &Strips,
                     unsigned Interleave) {
  if (Interleave == 1)
    return;
  DominatorTree DT(F);
  LoopInfo LI(DT);
  LLVMContext &Ctx = F.getContext();
  for (Loop *L : LI.getLoopsInPreorder()) {
    MDNode *ID = L->getLoopID();
    // Only the pixel and lane loops, which foldTailWhenVectorized marked.
    if (!L->isInnermost() || !ID ||
        !findOptionMDForLoopID(ID, "llvm.loop.vectorize.predicate.enable"))
      continue;
    unsigned Count = Interleave;
    if (!Count)
      Count = chooseInterleave(Kind, Strips.LaneLoops.contains(L->getHeader()),
                               countArithmetic(*L));
    if (Count < 2)
      continue;
    SmallVector<Metadata *, 4> Ops = {nullptr};
    Ops.append(ID->op_begin() + 1, ID->op_end());
    Ops.push_back(
        MDNode::get(Ctx, {MDString::get(Ctx, "llvm.loop.interleave.count"),
                          ConstantAsMetadata::get(ConstantInt::get(
                              Type::getInt32Ty(Ctx), Count))}));
    MDNode *NewID = MDNode::getDistinct(Ctx, Ops);
    NewID->replaceOperandWith(0, NewID);
    L->setLoopID(NewID);
  }
}

} // namespace

Function *buildKernel(Module &M, Function &Body, StringRef Name,
                      KernelKind Kind, unsigned NumPlanes,
                      const KernelOptions &Opts, unsigned Channels) {
  LLVMContext &Ctx = M.getContext();
  Type *Ptr = PointerType::getUnqual(Ctx);
  Type *I64 = Type::getInt64Ty(Ctx), *I32 = Type::getInt32Ty(Ctx);
  Type *F32 = Type::getFloatTy(Ctx), *F64 = Type::getDoubleTy(Ctx);
  Type *OutTy = Opts.DoubleOutput ? F64 : F32;
  bool HasPlanes = Kind != KernelKind::Original;
  unsigned NumShadeArgs = Body.arg_size() - (HasPlanes ? 2 : 0);
  unsigned NumParams = NumShadeArgs - shadeabi::ArgFirstParam;

  Body.setLinkage(GlobalValue::InternalLinkage);
  Body.addFnAttr(Attribute::AlwaysInline);

  // The loop: (I, J, Depth, Nx, Ny, Nz, S, T, DsDx, DsDy, DtDx, DtDy,
  // Uniforms, Plane*, R, G, B, Status, Begin, End).
  constexpr unsigned NumPixelInputs = FieldUniforms;
  const unsigned FirstPlane = NumPixelInputs + 1;
  SmallVector<Type *, 32> LoopTys(FirstPlane + NumPlanes + 4, Ptr);
  LoopTys.push_back(I64);
  LoopTys.push_back(I64);
  auto *Loop =
      Function::Create(FunctionType::get(Type::getVoidTy(Ctx), LoopTys, false),
                       GlobalValue::InternalLinkage, Name + ".loop", M);
  Loop->addFnAttr(Attribute::AlwaysInline);
  Loop->addFnAttr(Attribute::NoUnwind);
  for (const char *A : {"target-cpu", "target-features", "tune-cpu"})
    if (Body.hasFnAttribute(A))
      Loop->addFnAttr(Body.getFnAttribute(A));
  if (Opts.VectorBits)
    Loop->addFnAttr("prefer-vector-width", std::to_string(Opts.VectorBits));
  for (unsigned K = 0; K < LoopTys.size() - 2; ++K)
    Loop->addParamAttr(K, Attribute::NoAlias);
  Argument *In[NumPixelInputs];
  for (unsigned K = 0; K < NumPixelInputs; ++K)
    In[K] = Loop->getArg(K);
  Argument *Uniforms = Loop->getArg(NumPixelInputs);
  unsigned AfterPlanes = FirstPlane + NumPlanes;
  Argument *Out[3] = {Loop->getArg(AfterPlanes), Loop->getArg(AfterPlanes + 1),
                      Loop->getArg(AfterPlanes + 2)};
  Argument *StatusArg = Loop->getArg(AfterPlanes + 3);
  Argument *Begin = Loop->getArg(AfterPlanes + 4);
  Argument *End = Loop->getArg(AfterPlanes + 5);

  BasicBlock *Entry = BasicBlock::Create(Ctx, "entry", Loop);
  BasicBlock *Header = BasicBlock::Create(Ctx, "pixel", Loop);
  BasicBlock *Exit = BasicBlock::Create(Ctx, "exit", Loop);
  IRBuilder<> B(Entry);

  // Uniform inputs, once per call.
  SmallVector<Value *, 80> Args(NumShadeArgs, nullptr);
  auto Uniform = [&](unsigned K) {
    return B.CreateLoad(F64, B.CreateConstInBoundsGEP1_64(F64, Uniforms, K));
  };
  for (unsigned K = 0; K < 3; ++K)
    Args[shadeabi::ArgEye + K] = Uniform(K);
  for (unsigned K = 0; K < 48; ++K)
    Args[shadeabi::ArgViewInverse + K] = Uniform(3 + K);
  for (unsigned K = 0; K < NumParams; ++K) {
    Value *V = Uniform(shadeabi::NumGeometryUniforms + K);
    Type *ParamTy = Body.getArg(shadeabi::ArgFirstParam + K)->getType();
    if (ParamTy->isIntegerTy())
      V = B.CreateFPToSI(V, ParamTy);
    Args[shadeabi::ArgFirstParam + K] = V;
  }
  AllocaInst *Planes = nullptr;
  if (HasPlanes) {
    auto *ArrTy = ArrayType::get(Ptr, std::max(NumPlanes, 1u));
    Planes = B.CreateAlloca(ArrTy, nullptr, "planes");
    for (unsigned K = 0; K < NumPlanes; ++K)
      B.CreateStore(Loop->getArg(FirstPlane + K),
                    B.CreateConstInBoundsGEP2_32(ArrTy, Planes, 0, K));
  }
  // Loop iterations of the shader in this chunk (step 4).
  AllocaInst *Iterations = B.CreateAlloca(I64, nullptr, "iterations");
  B.CreateStore(ConstantInt::get(I64, 0), Iterations);
  B.CreateCondBr(B.CreateICmpSLT(Begin, End), Header, Exit);

  // One pixel.
  B.SetInsertPoint(Header);
  PHINode *Idx = B.CreatePHI(I64, 2, "idx");
  Idx->addIncoming(Begin, Entry);
  auto Load = [&](Type *Ty, Value *Base) {
    return B.CreateLoad(Ty, B.CreateInBoundsGEP(Ty, Base, Idx));
  };
  Args[shadeabi::ArgI] = Load(I32, In[0]);
  Args[shadeabi::ArgJ] = Load(I32, In[1]);
  Args[shadeabi::ArgDepth] = B.CreateFPExt(Load(F32, In[2]), F64);
  for (unsigned K = 0; K < 3; ++K)
    Args[shadeabi::ArgNormal + K] = B.CreateFPExt(Load(F32, In[3 + K]), F64);
  for (unsigned K = 0; K < 2; ++K)
    Args[shadeabi::ArgSurface + K] =
        B.CreateFPExt(Load(F32, In[FieldS + K]), F64);
  for (unsigned K = 0; K < 4; ++K)
    Args[shadeabi::ArgSurfaceDeriv + K] =
        B.CreateFPExt(Load(F32, In[FieldDsDx + K]), F64);
  if (HasPlanes) {
    Args.push_back(Planes);
    Args.push_back(Idx);
  }
  CallInst *BodyCall = B.CreateCall(&Body, Args);
  Value *Colour = BodyCall;
  for (unsigned K = 0; K < 3; ++K) {
    if (Channels & (1u << K)) {
      Value *C = B.CreateExtractValue(Colour, K);
      if (!Opts.DoubleOutput)
        C = B.CreateFPTrunc(C, F32);
      B.CreateStore(canonicalNaN(B, C),
                    B.CreateInBoundsGEP(OutTy, Out[K], Idx));
    }
  }
  Value *Next = B.CreateAdd(Idx, ConstantInt::get(I64, 1), "idx.next",
                            /*HasNUW=*/true, /*HasNSW=*/true);
  Idx->addIncoming(Next, Header);
  BranchInst *Latch = B.CreateCondBr(B.CreateICmpSLT(Next, End), Header, Exit);
  // Step 5: the vector loop's last iteration masks off the pixels past End.
  foldTailWhenVectorized(*Latch);
  B.SetInsertPoint(Exit);
  B.CreateRetVoid();
  InlineFunctionInfo IFI;
  if (InlineFunction(*BodyCall, IFI).isSuccess()) {
    if (Planes)
      forwardPlanePointers(*Planes, *Loop, FirstPlane, NumPlanes);
    PixelStrips Strips;
    if (Opts.Strips)
      stripMinePixelLoop(*Idx, *Latch, Strips);
    addIterationBudget(*Loop, Header, Strips, Iterations, StatusArg);
    setInterleaving(*Loop, Kind, Strips, Opts.Interleave);
  }

  // The entry point: unpack KernelArgs.
  auto *Kernel = Function::Create(
      FunctionType::get(Type::getVoidTy(Ctx), {Ptr, I64, I64}, false),
      GlobalValue::ExternalLinkage, Name, M);
  Kernel->addFnAttr(Attribute::NoUnwind);
  for (const char *A :
       {"target-cpu", "target-features", "tune-cpu", "prefer-vector-width"})
    if (Loop->hasFnAttribute(A))
      Kernel->addFnAttr(Loop->getFnAttribute(A));
  B.SetInsertPoint(BasicBlock::Create(Ctx, "entry", Kernel));
  auto *ArgsTy = ArrayType::get(Ptr, NumFields);
  Argument *KArgs = Kernel->getArg(0);
  auto Field = [&](unsigned F) {
    return B.CreateLoad(Ptr, B.CreateConstInBoundsGEP2_32(ArgsTy, KArgs, 0, F));
  };
  SmallVector<Value *, 32> LoopArgs;
  for (unsigned F = FieldI; F <= FieldUniforms; ++F)
    LoopArgs.push_back(Field(F));
  if (NumPlanes) {
    Value *PlaneArray = Field(FieldPlanes);
    for (unsigned K = 0; K < NumPlanes; ++K)
      LoopArgs.push_back(
          B.CreateLoad(Ptr, B.CreateConstInBoundsGEP1_64(Ptr, PlaneArray, K)));
  }
  for (unsigned F = FieldR; F <= FieldStatus; ++F)
    LoopArgs.push_back(Field(F));
  LoopArgs.push_back(Kernel->getArg(1));
  LoopArgs.push_back(Kernel->getArg(2));
  B.CreateCall(Loop, LoopArgs);
  B.CreateRetVoid();
  return Kernel;
}

} // namespace shaderjit
