//===- SharedDivisors.cpp - One division per divisor ----------------------===//
///
/// \file
/// Divisions q = a / d in one block by one divisor d (SharedDivisors.h).
/// With y = RN(1 / d), the one division left, each quotient is
///
///   q0 = RN(a y)               within 1.5 ulp of a / d
///   q1 = RN(q0 + RN(a - q0 d) y)   within 1/2 ulp + 2^-51 ulp: within 1 ulp
///   q  = RN(q1 + (a - q1 d) y)     = RN(a / d)
///
/// each line after the first two fused multiply-adds. The last line is
/// Markstein's theorem: with y within half an ulp of 1 / d and q1 within one
/// ulp of a / d, the remainder a - q1 d is exact and q is the correctly
/// rounded quotient, provided that nothing overflows or underflows. That
/// holds when 2^-200 <= |d| <= 2^200 and 2^-300 <= |a| <= 2^300: then
/// 2^-501 < |a / d| < 2^501, and y, every product and the remainder's last
/// bit stay far inside the exponent range. A zero a gives q0 = a / d
/// exactly (the signed zero) and a zero q, so q takes q0's sign, which is
/// q's own for every other a. If any lane is outside, the block divides as
/// written, on a branch the common case does not take.
///
//===----------------------------------------------------------------------===//

#include "JIT/SharedDivisors.h"

#include "llvm/ADT/STLExtras.h"
#include "llvm/ADT/SmallPtrSet.h"
#include "llvm/ADT/SmallVector.h"
#include "llvm/ADT/bit.h"
#include "llvm/IR/Function.h"
#include "llvm/IR/IRBuilder.h"
#include "llvm/IR/Instructions.h"
#include "llvm/IR/IntrinsicInst.h"
#include "llvm/IR/MDBuilder.h"
#include "llvm/Transforms/Utils/BasicBlockUtils.h"

using namespace llvm;

namespace shaderjit {
namespace {

/// The range in which the refinement is exact (the file comment).
constexpr double MinDivisor = 0x1p-200, MaxDivisor = 0x1p200;
constexpr double MinNumerator = 0x1p-300, MaxNumerator = 0x1p300;

bool hasFMA(const Function &F) {
  if (!F.hasFnAttribute("target-features"))
    return false;
  SmallVector<StringRef, 64> Features;
  F.getFnAttribute("target-features").getValueAsString().split(Features, ',');
  return is_contained(Features, "+fma");
}

bool isDoubleDivision(const Instruction &I) {
  return I.getOpcode() == Instruction::FDiv &&
         I.getType()->getScalarType()->isDoubleTy();
}

/// The divisions by First's divisor in First's block not Taken, First and
/// those after it whose numerators are available where First is.
SmallVector<Instruction *, 4>
divisionsLike(Instruction &First, const SmallPtrSetImpl<Instruction *> &Taken) {
  SmallVector<Instruction *, 4> Group;
  Value *D = First.getOperand(1);
  for (Instruction &I :
       make_range(First.getIterator(), First.getParent()->end())) {
    if (!isDoubleDivision(I) || I.getOperand(1) != D || Taken.contains(&I))
      continue;
    auto *A = dyn_cast<Instruction>(I.getOperand(0));
    if (A && A->getParent() == First.getParent() && !A->comesBefore(&First))
      continue;
    Group.push_back(&I);
  }
  return Group;
}

/// A static estimate, in cycles per pass through a block, of its two
/// resources that divisions compete for: the divider, which takes about 2
/// cycles per double lane of a division and 3 of a square root at every
/// vector width of current x86 cores, and the two vector ports, which take
/// the other arithmetic at about one instruction per port and cycle.
/// Refining trades the first for the second, so it pays only while the
/// divider is the bound.
struct BlockCost {
  double Divider = 0;
  double Ports = 0;

  /// Vector-port instructions of one refined quotient (a multiply, four
  /// fused multiply-adds, the sign, the numerator's magnitude and its part
  /// of the range tests) and of a group (the divisor's range test, the
  /// numerators' two compares and the reduction).
  static constexpr double PerQuotient = 10, PerGroup = 9;
  /// Blocks shorter than 256 other vector instructions are left alone: the
  /// refinement lengthens the divisions' chain, and in short loop bodies
  /// (the lane loops of pixel strips) it measured no faster.
  static constexpr double MinPorts = 128;

  BlockCost refined(ArrayRef<Instruction *> Group) const {
    BlockCost C = *this;
    C.Divider -= (Group.size() - 1) * 2.0 * lanes(*Group.front());
    C.Ports += (PerQuotient * Group.size() + PerGroup) / 2;
    return C;
  }
  static unsigned lanes(const Instruction &I) {
    auto *VT = dyn_cast<FixedVectorType>(I.getType());
    return VT ? VT->getNumElements() : 1;
  }
};

BlockCost blockCost(const BasicBlock &BB) {
  BlockCost C;
  for (const Instruction &I : BB) {
    if (I.getOpcode() == Instruction::FDiv)
      C.Divider += 2.0 * BlockCost::lanes(I);
    else if (auto *II = dyn_cast<IntrinsicInst>(&I);
             II && II->getIntrinsicID() == Intrinsic::sqrt)
      C.Divider += 3.0 * BlockCost::lanes(I);
    else if (I.isBinaryOp() || I.isUnaryOp() || I.isCast() || isa<CmpInst>(I) ||
             isa<SelectInst>(I) || isa<IntrinsicInst>(I) ||
             isa<ShuffleVectorInst>(I))
      C.Ports += 0.5;
  }
  return C;
}

/// Replaces Group's divisions (divisionsLike) by the refinement, computed
/// where the first one was, and the divisions on the fallback branch.
void refine(ArrayRef<Instruction *> Group) {
  Instruction &First = *Group.front();
  Value *D = First.getOperand(1);
  Type *Ty = First.getType();
  IRBuilder<> B(&First);
  // Magnitudes as the bits of |x|, which order as the magnitudes do.
  Type *BitsTy = Ty->getWithNewType(B.getInt64Ty());
  auto MagnitudeBits = [&](Value *V) {
    return B.CreateAnd(B.CreateBitCast(V, BitsTy),
                       ConstantInt::get(BitsTy, ~(uint64_t(1) << 63)));
  };
  auto Bits = [&](double X) {
    return ConstantInt::get(BitsTy, bit_cast<uint64_t>(X));
  };
  auto FMA = [&](Value *X, Value *Y, Value *Z) {
    return B.CreateIntrinsic(Intrinsic::fma, {Ty}, {X, Y, Z});
  };

  Value *Y = B.CreateFDiv(ConstantFP::get(Ty, 1.0), D, "recip");
  // MinDivisor <= |d| <= MaxDivisor: one unsigned compare of the offset.
  Value *Safe = B.CreateICmpULE(
      B.CreateSub(MagnitudeBits(D), Bits(MinDivisor)),
      ConstantInt::get(BitsTy, bit_cast<uint64_t>(MaxDivisor) -
                                   bit_cast<uint64_t>(MinDivisor)));
  // Every numerator zero or MinNumerator <= |a| <= MaxNumerator: the least
  // of |a| - 1 (a zero wraps to the largest) and the greatest |a|.
  Value *Least = nullptr, *Greatest = nullptr;
  SmallVector<Value *, 4> Refined;
  for (Instruction *Div : Group) {
    Value *A = Div->getOperand(0);
    Value *Q0 = B.CreateFMul(A, Y);
    Value *Q1 = FMA(FMA(B.CreateFNeg(Q0), D, A), Y, Q0);
    Value *Q = FMA(FMA(B.CreateFNeg(Q1), D, A), Y, Q1);
    // q has q0's sign but for a zero a, where q0 is the signed zero a / d.
    Refined.push_back(B.CreateBinaryIntrinsic(
        Intrinsic::copysign, Q, Q0, nullptr, Div->getName() + ".refined"));
    Value *Magnitude = MagnitudeBits(A);
    Value *BelowOne = B.CreateSub(Magnitude, ConstantInt::get(BitsTy, 1));
    Least = Least ? B.CreateBinaryIntrinsic(Intrinsic::umin, Least, BelowOne)
                  : BelowOne;
    Greatest =
        Greatest ? B.CreateBinaryIntrinsic(Intrinsic::umax, Greatest, Magnitude)
                 : Magnitude;
  }
  Safe = B.CreateAnd(
      Safe, B.CreateICmpUGE(
                Least, ConstantInt::get(BitsTy,
                                        bit_cast<uint64_t>(MinNumerator) - 1)));
  Safe = B.CreateAnd(Safe, B.CreateICmpULE(Greatest, Bits(MaxNumerator)));
  if (Ty->isVectorTy())
    Safe = B.CreateAndReduce(Safe);
  // The masked-off lanes of a vector loop's last iteration may be poison.
  Safe = B.CreateFreeze(Safe, "divisors.safe");

  BasicBlock *Head = First.getParent();
  BasicBlock *Tail = SplitBlock(Head, First.getIterator(),
                                static_cast<DominatorTree *>(nullptr), nullptr,
                                nullptr, Head->getName() + ".divided");
  LLVMContext &Ctx = Head->getContext();
  BasicBlock *Exact = BasicBlock::Create(Ctx, Head->getName() + ".exact",
                                         Head->getParent(), Tail);
  Head->getTerminator()->eraseFromParent();
  BranchInst::Create(Tail, Exact, Safe, Head)
      ->setMetadata(LLVMContext::MD_prof,
                    MDBuilder(Ctx).createLikelyBranchWeights());
  SmallVector<Value *, 4> Divided;
  for (Instruction *Div : Group) {
    Instruction *Copy = Div->clone();
    Copy->insertInto(Exact, Exact->end());
    Copy->setName(Div->getName() + ".exact");
    Divided.push_back(Copy);
  }
  BranchInst::Create(Tail, Exact);

  IRBuilder<> T(&Tail->front());
  for (auto [Div, R, X] : zip(Group, Refined, Divided)) {
    PHINode *P = T.CreatePHI(Ty, 2);
    P->addIncoming(R, Head);
    P->addIncoming(X, Exact);
    Div->replaceAllUsesWith(P);
    P->takeName(Div);
  }
  // Only now: the phis go before the first division.
  for (Instruction *Div : Group)
    Div->eraseFromParent();
}

} // namespace

bool shareDivisors(Function &F, bool ShortBlocks) {
  if (!hasFMA(F))
    return false;
  SmallVector<BasicBlock *, 16> Blocks;
  for (BasicBlock &BB : F)
    Blocks.push_back(&BB);
  bool Changed = false;
  for (BasicBlock *BB : Blocks) {
    // The groups, in order; each division belongs to the first that takes
    // it. Refining one splits the block after the ones before it, so the
    // later groups stay within one block.
    SmallVector<SmallVector<Instruction *, 4>, 8> Groups;
    SmallPtrSet<Instruction *, 16> Taken;
    for (Instruction &I : *BB) {
      if (!isDoubleDivision(I) || Taken.contains(&I))
        continue;
      SmallVector<Instruction *, 4> Group = divisionsLike(I, Taken);
      if (Group.size() < 2)
        continue;
      Taken.insert(Group.begin(), Group.end());
      Groups.push_back(std::move(Group));
    }
    if (Groups.empty())
      continue;
    BlockCost Cost = blockCost(*BB);
    if (!ShortBlocks && Cost.Ports < BlockCost::MinPorts)
      continue;
    for (ArrayRef<Instruction *> Group : Groups) {
      BlockCost After = Cost.refined(Group);
      if (std::max(After.Divider, After.Ports) >=
          std::max(Cost.Divider, Cost.Ports))
        break;
      refine(Group);
      Cost = After;
      Changed = true;
    }
  }
  return Changed;
}

PreservedAnalyses SharedDivisorsPass::run(Function &F,
                                          FunctionAnalysisManager &) {
  return shareDivisors(F, ShortBlocks) ? PreservedAnalyses::none()
                                       : PreservedAnalyses::all();
}

} // namespace shaderjit
