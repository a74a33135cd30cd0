//===- Canonicalize.cpp - The scalar, inlined, SSA shade function ---------===//
///
/// \file
/// Turns the module clang emitted into the canonical form the specializer
/// analyses (docs/architecture.md; the layout is in ShadeABI.h):
///
/// 1. Under the x86-64 C ABI the shader receives Vec and Matrix by `byval`
///    pointer. A wrapper `sj.shade` takes every standard input and control
///    parameter as a scalar, builds those aggregates in allocas, passes a
///    zeroed ImageStruct as `dib`, calls the shader and returns the colour
///    SetPixelColor stored (black if it never ran).
/// 2. Every function is marked always-inline (the dialect has no recursion),
///    inlined into the wrapper and dropped, so the library specializes with
///    the shader. After SROA, surface_st() and the texture lookups are
///    lowered (TextureLowering.cpp).
/// 3. SROA, EarlyCSE, InstCombine, SimplifyCFG and LICM leave SSA values for
///    every input and intermediate, with loop invariants outside loops; a
///    single return and LCSSA form give the splitter one exit and loop
///    results that live outside their loops.
/// 4. Before any optimization, C's undefined behaviour on integers and
///    conversions gets a defined result (docs/dialect.md), so that no pass
///    can exploit it differently in the original, the loader and the reader,
///    and no shader can trap: x / 0 and x % 0 are 0, INT_MIN / -1 is INT_MIN
///    and INT_MIN % -1 is 0; signed overflow wraps; shift amounts are taken
///    modulo the width; double-to-int conversions saturate (NaN gives 0);
///    fmin and fmax order -0 below +0 whatever the operands' order.
/// 5. A final check rejects anything the analyses do not model: calls other
///    than pure intrinsics and the texture lookup, and stores.
///
//===----------------------------------------------------------------------===//

#include "Frontend/Frontend.h"
#include "Support/AnalysisManagers.h"
#include "Support/ShadeABI.h"

#include "llvm/Analysis/CGSCCPassManager.h"
#include "llvm/Analysis/LoopAnalysisManager.h"
#include "llvm/Bitcode/BitcodeReader.h"
#include "llvm/IR/IRBuilder.h"
#include "llvm/IR/InstIterator.h"
#include "llvm/IR/Instructions.h"
#include "llvm/IR/IntrinsicInst.h"
#include "llvm/IR/Module.h"
#include "llvm/IR/PassManager.h"
#include "llvm/IR/Verifier.h"
#include "llvm/Passes/PassBuilder.h"
#include "llvm/Support/Error.h"
#include "llvm/Support/MemoryBuffer.h"
#include "llvm/Transforms/IPO/AlwaysInliner.h"
#include "llvm/Transforms/IPO/GlobalDCE.h"
#include "llvm/Transforms/InstCombine/InstCombine.h"
#include "llvm/Transforms/Scalar/ADCE.h"
#include "llvm/Transforms/Scalar/EarlyCSE.h"
#include "llvm/Transforms/Scalar/LICM.h"
#include "llvm/Transforms/Scalar/SROA.h"
#include "llvm/Transforms/Scalar/SimplifyCFG.h"
#include "llvm/Transforms/Utils/LCSSA.h"
#include "llvm/Transforms/Utils/UnifyFunctionExitNodes.h"

using namespace llvm;

namespace shaderjit {

namespace {

Error internalError(const Twine &Msg) {
  return createStringError(inconvertibleErrorCode(),
                           "internal error: " + Msg.str());
}

/// Names for the scalar arguments, for readable IR.
std::vector<std::string> argumentNames(const ShaderInterface &Iface) {
  std::vector<std::string> Names = {"i", "j"};
  for (const char *C : {"x", "y", "z"})
    Names.push_back(std::string("eye_position.") + C);
  for (const char *C : {"x", "y", "z"})
    Names.push_back(std::string("surface_normal.") + C);
  Names.push_back("depth");
  for (const char *M : {"view_inverse", "model_inverse", "shade_inverse"})
    for (int R = 0; R < 4; ++R)
      for (int C = 0; C < 4; ++C)
        Names.push_back(std::string(M) + ".m" + std::to_string(R) +
                        std::to_string(C));
  for (const char *S : {"s", "t", "dsdx", "dsdy", "dtdx", "dtdy"})
    Names.push_back(std::string("surface_st.") + S);
  for (const ParamInfo &P : Iface.Params)
    Names.push_back(P.Name);
  return Names;
}

Expected<Function *> buildWrapper(Module &M, Function &Shader,
                                  const ShaderInterface &Iface) {
  LLVMContext &Ctx = M.getContext();
  Type *F64 = Type::getDoubleTy(Ctx), *I32 = Type::getInt32Ty(Ctx);
  unsigned NumParams = Iface.Params.size();
  if (Shader.arg_size() != NumStandardParams + NumParams)
    return internalError("unexpected lowering of the shader's signature");

  SmallVector<Type *, 80> ArgTys = {I32, I32};
  ArgTys.append(shadeabi::ArgFirstParam - 2, F64);
  for (const ParamInfo &P : Iface.Params)
    ArgTys.push_back(P.Type == ParamInfo::Kind::Int ? I32 : F64);
  Type *RetTy = StructType::get(Ctx, {F64, F64, F64});
  auto *Wrapper = Function::Create(FunctionType::get(RetTy, ArgTys, false),
                                   GlobalValue::ExternalLinkage,
                                   shadeabi::ShadeFunction, M);
  for (const char *A : {"target-cpu", "target-features", "tune-cpu"})
    if (Shader.hasFnAttribute(A))
      Wrapper->addFnAttr(Shader.getFnAttribute(A));
  Wrapper->addFnAttr(Attribute::NoUnwind);
  std::vector<std::string> Names = argumentNames(Iface);
  for (unsigned K = 0; K < Wrapper->arg_size(); ++K) {
    Wrapper->getArg(K)->setName(Names[K]);
    if (shadeabi::isPixelArg(K))
      Wrapper->addParamAttr(K, Attribute::get(Ctx, shadeabi::PixelAttr));
  }

  IRBuilder<> B(BasicBlock::Create(Ctx, "entry", Wrapper));
  // Fills an alloca of N doubles from consecutive wrapper arguments.
  auto Aggregate = [&](unsigned FirstArg, unsigned N, const Twine &Name) {
    AllocaInst *A = B.CreateAlloca(ArrayType::get(F64, N), nullptr, Name);
    for (unsigned K = 0; K < N; ++K)
      B.CreateStore(
          Wrapper->getArg(FirstArg + K),
          B.CreateConstInBoundsGEP2_32(A->getAllocatedType(), A, 0, K));
    return A;
  };
  AllocaInst *Eye = Aggregate(shadeabi::ArgEye, 3, "eye_position");
  AllocaInst *Normal = Aggregate(shadeabi::ArgNormal, 3, "surface_normal");
  AllocaInst *View = Aggregate(shadeabi::ArgViewInverse, 16, "view_inverse");
  AllocaInst *Model = Aggregate(shadeabi::ArgModelInverse, 16, "model_inverse");
  AllocaInst *Shade = Aggregate(shadeabi::ArgShadeInverse, 16, "shade_inverse");
  AllocaInst *Image = B.CreateAlloca(ArrayType::get(F64, 3), nullptr, "dib");
  for (unsigned K = 0; K < 3; ++K)
    B.CreateStore(
        ConstantFP::get(F64, 0.0),
        B.CreateConstInBoundsGEP2_32(Image->getAllocatedType(), Image, 0, K));

  // The shader's arguments, by standard position.
  Value *Standard[NumStandardParams] = {Wrapper->getArg(shadeabi::ArgI),
                                        Wrapper->getArg(shadeabi::ArgJ),
                                        Eye,
                                        Normal,
                                        Wrapper->getArg(shadeabi::ArgDepth),
                                        View,
                                        Model,
                                        Shade,
                                        Image};
  SmallVector<Value *, 32> CallArgs;
  for (unsigned K = 0; K < Shader.arg_size(); ++K) {
    Argument *Formal = Shader.getArg(K);
    Value *Actual =
        K < NumStandardParams
            ? Standard[K]
            : Wrapper->getArg(shadeabi::ArgFirstParam + K - NumStandardParams);
    // A Texture is a struct of one double: passed as a double while the
    // x86-64 ABI has SSE registers left for it, else in memory, byval. The
    // handle goes into a copy of its own then (SROA removes it).
    if (K >= NumStandardParams && Formal->getType()->isPointerTy() &&
        Iface.Params[K - NumStandardParams].Type == ParamInfo::Kind::Texture &&
        Shader.getParamByValType(K)) {
      AllocaInst *Copy =
          B.CreateAlloca(Shader.getParamByValType(K), nullptr,
                         Iface.Params[K - NumStandardParams].Name);
      B.CreateStore(Actual, Copy);
      Actual = Copy;
    }
    if (Actual->getType() != Formal->getType())
      return internalError("unexpected lowering of shader parameter " +
                           Twine(K + 1));
    CallArgs.push_back(Actual);
  }
  CallInst *Call = B.CreateCall(&Shader, CallArgs);
  // The call keeps the ABI attributes (byval) of the callee's parameters.
  Call->setAttributes(Shader.getAttributes());

  Value *Colour = PoisonValue::get(RetTy);
  for (unsigned K = 0; K < 3; ++K) {
    Value *C = B.CreateLoad(F64, B.CreateConstInBoundsGEP2_32(
                                     Image->getAllocatedType(), Image, 0, K));
    Colour = B.CreateInsertValue(Colour, C, K);
  }
  B.CreateRet(Colour);
  return Wrapper;
}

/// Rejects what the analyses do not model. After canonicalization a valid
/// shader holds only arithmetic, comparisons, phis, selects, loads from
/// constant tables and pure intrinsics.
Error checkCanonical(Function &F) {
  for (Instruction &I : instructions(F)) {
    if (auto *CB = dyn_cast<CallBase>(&I)) {
      // Pure intrinsics only: the transcendental functions are the
      // library's own code, inlined; the exact ones (sqrt, floor, fabs,
      // ...) are intrinsics.
      Function *Callee = CB->getCalledFunction();
      if (Callee && Callee->getName() == shadeabi::TextureLookup)
        continue;
      if (!Callee || !CB->doesNotAccessMemory() || !Callee->isIntrinsic())
        return internalError(
            "the canonical shader still calls '" +
            (Callee ? Callee->getName() : StringRef("<indirect>")) + "'");
    } else if (I.mayWriteToMemory()) {
      return internalError("the canonical shader still writes memory");
    }
  }
  return Error::success();
}

/// I (an fptosi or fptoui) with the result of llvm.fpto[su]i.sat: the
/// operand is clamped to the integer type's range (NaN to 0) and then
/// converted, which is always defined. Not the intrinsic itself: x86 has no
/// vector form of it before AVX10.2, so the backend would convert lane by
/// lane, a scalar conversion, two clamps and an insert per lane, in every
/// vectorized kernel; compares, selects and a plain conversion vectorize.
Value *saturatingConversion(IRBuilder<> &B, Instruction &I) {
  bool Signed = I.getOpcode() == Instruction::FPToSI;
  Value *X = I.getOperand(0);
  Type *FT = X->getType();
  unsigned W = I.getType()->getScalarSizeInBits();
  APInt IMin = Signed ? APInt::getSignedMinValue(W) : APInt::getMinValue(W);
  APInt IMax = Signed ? APInt::getSignedMaxValue(W) : APInt::getMaxValue(W);
  // The range's ends as FT values inside the range: IMin is 0 or a power
  // of two, exact; IMax rounds down where FT lacks the bits (2^63 - 1 in a
  // double becomes 2^63 - 1024).
  APFloat Lo(FT->getFltSemantics()), Hi(FT->getFltSemantics());
  Lo.convertFromAPInt(IMin, Signed, APFloat::rmTowardZero);
  bool HiInexact = Hi.convertFromAPInt(IMax, Signed, APFloat::rmTowardZero) ==
                   APFloat::opInexact;
  Value *C = B.CreateSelect(B.CreateFCmpOLT(X, ConstantFP::get(FT, Lo)),
                            ConstantFP::get(FT, Lo), X);
  C = B.CreateSelect(B.CreateFCmpOGT(C, ConstantFP::get(FT, Hi)),
                     ConstantFP::get(FT, Hi), C);
  C = B.CreateSelect(B.CreateFCmpUNO(X, X), ConstantFP::get(FT, 0.0), C);
  Value *R =
      Signed ? B.CreateFPToSI(C, I.getType()) : B.CreateFPToUI(C, I.getType());
  // Where IMax rounded down, values from the next FT value up saturate to
  // IMax itself rather than to the rounded bound.
  if (HiInexact) {
    APFloat Above = Hi;
    Above.next(/*nextDown=*/false);
    R = B.CreateSelect(B.CreateFCmpOGE(X, ConstantFP::get(FT, Above)),
                       ConstantInt::get(I.getType(), IMax), R);
  }
  return R;
}

/// I (llvm.minnum or llvm.maxnum, C's fmin and fmax) with a result that
/// does not depend on the operands' order: the lesser or greater number,
/// -0 below +0, a NaN only if both are. The intrinsics may return either
/// operand when they compare equal, and the x86 backend returns whichever
/// ended up second, so fmax(-0, +0) could differ between the original and
/// a reader. Equal operands have equal bits but for zeros' signs, which the
/// bits' and (maximum) or or (minimum) settle.
Value *orderedMinMax(IRBuilder<> &B, IntrinsicInst &I) {
  bool Max = I.getIntrinsicID() == Intrinsic::maxnum;
  Value *A = I.getArgOperand(0), *C = I.getArgOperand(1);
  Value *AFirst = Max ? B.CreateFCmpOGT(A, C) : B.CreateFCmpOLT(A, C);
  Value *R = B.CreateSelect(B.CreateOr(AFirst, B.CreateFCmpUNO(C, C)), A, C);
  Type *BitsTy = A->getType()->getWithNewType(B.getInt64Ty());
  Value *ABits = B.CreateBitCast(A, BitsTy),
        *CBits = B.CreateBitCast(C, BitsTy);
  Value *Equal = B.CreateBitCast(
      Max ? B.CreateAnd(ABits, CBits) : B.CreateOr(ABits, CBits), A->getType());
  return B.CreateSelect(B.CreateFCmpOEQ(A, C), Equal, R, I.getName());
}

/// Step 4 on one function.
void defineUndefinedBehaviour(Function &F) {
  SmallVector<Instruction *, 32> Work;
  for (Instruction &I : instructions(F))
    Work.push_back(&I);
  for (Instruction *I : Work) {
    // Wrapping arithmetic: drop nsw/nuw/exact.
    if (isa<OverflowingBinaryOperator>(I)) {
      I->setHasNoSignedWrap(false);
      I->setHasNoUnsignedWrap(false);
    }
    if (isa<PossiblyExactOperator>(I))
      I->setIsExact(false);
    IRBuilder<> B(I);
    switch (I->getOpcode()) {
    case Instruction::SDiv:
    case Instruction::SRem:
    case Instruction::UDiv:
    case Instruction::URem: {
      Value *X = I->getOperand(0), *D = I->getOperand(1);
      Type *T = D->getType();
      Value *Zero = B.CreateICmpEQ(D, ConstantInt::get(T, 0));
      Value *Bad = Zero;
      if (I->getOpcode() == Instruction::SDiv ||
          I->getOpcode() == Instruction::SRem) {
        unsigned W = T->getIntegerBitWidth();
        Value *Overflow = B.CreateAnd(
            B.CreateICmpEQ(D, ConstantInt::getSigned(T, -1)),
            B.CreateICmpEQ(X,
                           ConstantInt::get(T, APInt::getSignedMinValue(W))));
        Bad = B.CreateOr(Zero, Overflow);
      }
      // Dividing by 1 instead gives INT_MIN / -1's wrapped result (and a
      // remainder of 0) for free.
      Value *SafeD = B.CreateSelect(Bad, ConstantInt::get(T, 1), D);
      Value *Q =
          B.CreateBinOp(Instruction::BinaryOps(I->getOpcode()), X, SafeD);
      Value *R = B.CreateSelect(Zero, ConstantInt::get(T, 0), Q);
      I->replaceAllUsesWith(R);
      I->eraseFromParent();
      break;
    }
    case Instruction::Shl:
    case Instruction::LShr:
    case Instruction::AShr: {
      Type *T = I->getType();
      unsigned W = T->getScalarSizeInBits();
      if (isPowerOf2_32(W))
        I->setOperand(
            1, B.CreateAnd(I->getOperand(1), ConstantInt::get(T, W - 1)));
      break;
    }
    case Instruction::FPToSI:
    case Instruction::FPToUI: {
      I->replaceAllUsesWith(saturatingConversion(B, *I));
      I->eraseFromParent();
      break;
    }
    case Instruction::Call:
      if (auto *II = dyn_cast<IntrinsicInst>(I);
          II &&
          (II->getIntrinsicID() == Intrinsic::maxnum ||
           II->getIntrinsicID() == Intrinsic::minnum) &&
          II->getType()->getScalarType()->isDoubleTy()) {
        I->replaceAllUsesWith(orderedMinMax(B, *II));
        I->eraseFromParent();
      }
      break;
    default:
      break;
    }
  }
}

} // namespace

Error canonicalizeShader(Module &M, const ShaderInterface &Iface) {
  Function *Shader = M.getFunction(Iface.FunctionName);
  if (!Shader || Shader->isDeclaration())
    return internalError("shader function '" + Iface.FunctionName +
                         "' missing from the module");
  Expected<Function *> Wrapper = buildWrapper(M, *Shader, Iface);
  if (!Wrapper)
    return Wrapper.takeError();

  for (Function &F : M) {
    if (F.isDeclaration() || &F == *Wrapper)
      continue;
    F.removeFnAttr(Attribute::NoInline);
    F.removeFnAttr(Attribute::OptimizeNone);
    F.addFnAttr(Attribute::AlwaysInline);
    F.setLinkage(GlobalValue::InternalLinkage);
  }
  for (Function &F : M)
    if (!F.isDeclaration())
      defineUndefinedBehaviour(F);

  PassBuilder PB;
  AnalysisManagers AM(PB);

  // Inlined and in SSA, the surface inputs and texture lookups are lowered
  // (step 2b) before anything combines their coordinates.
  ModulePassManager Inline;
  Inline.addPass(AlwaysInlinerPass(/*InsertLifetimeIntrinsics=*/false));
  Inline.addPass(GlobalDCEPass());
  Inline.addPass(
      createModuleToFunctionPassAdaptor(SROAPass(SROAOptions::ModifyCFG)));
  Inline.run(M, AM.MAM);
  if (Function *F = M.getFunction(shadeabi::ShadeFunction)) {
    lowerSurfaceInputs(*F);
    AM.FAM.invalidate(*F, PreservedAnalyses::none());
  }

  FunctionPassManager FPM;
  FPM.addPass(EarlyCSEPass());
  FPM.addPass(InstCombinePass());
  FPM.addPass(SimplifyCFGPass());
  FPM.addPass(createFunctionToLoopPassAdaptor(LICMPass(LICMOptions()),
                                              /*UseMemorySSA=*/true));
  FPM.addPass(SROAPass(SROAOptions::ModifyCFG));
  FPM.addPass(InstCombinePass());
  FPM.addPass(SimplifyCFGPass());
  FPM.addPass(ADCEPass());
  FPM.addPass(UnifyFunctionExitNodesPass());
  FPM.addPass(LCSSAPass());

  ModulePassManager MPM;
  MPM.addPass(createModuleToFunctionPassAdaptor(std::move(FPM)));
  MPM.addPass(GlobalDCEPass());
  MPM.run(M, AM.MAM);

  Function *F = M.getFunction(shadeabi::ShadeFunction);
  if (!F)
    return internalError("the shade function vanished");
  if (verifyFunction(*F, &errs()))
    return internalError("the canonical shader does not verify");
  return checkCanonical(*F);
}

} // namespace shaderjit

namespace shaderjit {

Expected<std::unique_ptr<Module>> loadShaderModule(const Shader &S,
                                                   LLVMContext &Ctx) {
  auto Buf = MemoryBuffer::getMemBuffer(S.bitcode(), S.fileName(),
                                        /*RequiresNullTerminator=*/false);
  return parseBitcodeFile(Buf->getMemBufferRef(), Ctx);
}

} // namespace shaderjit
