//===- PixelStrips.cpp - Vectorizing around uniform loops -----------------===//
///
/// \file
/// Strip-mines the pixel loop around the shader's uniform loops.
///
/// A value is *varying* if it depends on the pixel: on the pixel index, on
/// a load from it, on any store, or on control that does (an instruction
/// under a varying branch, a phi where its paths join). Everything else is
/// *uniform*. When every shader loop's control is uniform, the pixel loop's
/// control flow, with the blocks under varying branches set aside, is the
/// same for every pixel, so it can run once per strip of StripWidth pixels,
/// with each block's varying work in a *lane loop* over the strip:
///
///   for (S = Begin; S < End; S += StripWidth) {   // the pixel loop
///     Lanes = min(End - S, StripWidth);
///     <uniform work of block B>                   // once per strip
///     for (Lane = 0; Lane < Lanes; ++Lane)        // B's lane loop
///       <varying work of B for pixel S + Lane>
///     <B's uniform branch>
///   }
///
/// A varying branch, with the blocks it controls up to where its paths
/// join, moves into the lane loop of the block it ends: the vectorizer
/// if-converts it there as it does in a loop-free shader. Inside a shader
/// loop those blocks must stay within one iteration; a uniform branch that
/// jumps into them is taken per lane too. Varying values used in another lane
/// loop than their own go through slot arrays of StripWidth elements (one per
/// lane), as do the varying phis of the uniform control flow (a shader loop's
/// running sum); address arithmetic and loads of read-only memory (the inputs)
/// are recomputed instead. Per pixel, every instruction runs with the same
/// operands as before, so the results are the same bits; only the order
/// across pixels changes, which is why the loop may not read memory it
/// writes.
///
//===----------------------------------------------------------------------===//

#include "JIT/PixelStrips.h"

#include "llvm/ADT/DenseMap.h"
#include "llvm/ADT/SetVector.h"
#include "llvm/Analysis/LoopInfo.h"
#include "llvm/Analysis/PostDominators.h"
#include "llvm/Analysis/ValueTracking.h"
#include "llvm/IR/Dominators.h"
#include "llvm/IR/IRBuilder.h"
#include "llvm/IR/IntrinsicInst.h"
#include "llvm/IR/PatternMatch.h"

using namespace llvm;

namespace shaderjit {

namespace {

class StripMiner {
public:
  StripMiner(PHINode &Index, BranchInst &Latch, PixelStrips &Out)
      : F(*Index.getFunction()), Ctx(F.getContext()), Index(Index),
        Latch(Latch), Out(Out) {}

  bool run();

private:
  /// The lane loop of one block of the uniform control flow.
  struct LaneLoop {
    BasicBlock *Head = nullptr;
    PHINode *Lane = nullptr;
    /// The pixel of this lane: strip start + Lane. New instructions of
    /// the loop (reloads, recomputations) go after Cursor.
    Instruction *Cursor = nullptr;
    DenseMap<Value *, Value *> Local;
    /// The block's varying instructions moved here, terminator included.
    SmallVector<Instruction *, 32> Moved;
  };

  /// The blocks under a varying branch, up to Join, where its paths meet.
  struct Region {
    BasicBlock *Join = nullptr;
    SmallVector<BasicBlock *, 8> Blocks;
  };

  bool matchLatch();
  void splitPhiEdges();
  bool classify();
  bool findRegions(BasicBlock *&Widen);
  int markControlDependence(function_ref<void(Value *)> Mark);
  BasicBlock *ownerOf(BasicBlock *BB) const;
  bool recomputable(Value *V, unsigned Depth = 0) const;
  void buildLaneLoop(BasicBlock *U);
  AllocaInst *slotOf(Instruction *I);
  Value *valueIn(Value *V, BasicBlock *Owner);
  void storeToSlot(Value *V, AllocaInst *Slot, BasicBlock *Owner,
                   Instruction *Before);

  Function &F;
  LLVMContext &Ctx;
  PHINode &Index;
  BranchInst &Latch;
  PixelStrips &Out;
  Loop *Pixel = nullptr;
  BinaryOperator *Step = nullptr;
  Value *End = nullptr;
  std::unique_ptr<DominatorTree> DT;
  std::unique_ptr<PostDominatorTree> PDT;
  std::unique_ptr<LoopInfo> LI;

  SmallPtrSet<const Value *, 32> Varying;
  /// A block under a varying branch -> the uniform block that branch ends.
  DenseMap<BasicBlock *, BasicBlock *> RegionEntry;
  /// A varying branch's block -> the blocks it controls.
  DenseMap<BasicBlock *, Region> Regions;
  /// The varying phis of the uniform control flow (in order; the keys of
  /// Incoming), with their incoming values and blocks as they were before
  /// the rewrite.
  SmallVector<PHINode *, 8> Demoted;
  DenseMap<PHINode *, SmallVector<std::pair<Value *, BasicBlock *>, 2>>
      Incoming;
  /// Uniform blocks that get a lane loop, in function order.
  SmallVector<BasicBlock *, 16> Owners;
  DenseMap<BasicBlock *, LaneLoop> Loops;
  /// Lane-loop header -> the uniform block it belongs to.
  DenseMap<BasicBlock *, BasicBlock *> HeadOwner;
  DenseMap<Instruction *, AllocaInst *> Slots;
  /// Varying values recomputed where used, with their operands as they
  /// were (the rewrite changes the originals' operands).
  DenseMap<Instruction *, SmallVector<Value *, 4>> Recomputed;
};

bool StripMiner::matchLatch() {
  if (!Latch.isConditional() || Index.getNumIncomingValues() != 2)
    return false;
  auto *Cmp = dyn_cast<ICmpInst>(Latch.getCondition());
  if (!Cmp || Cmp->getPredicate() != ICmpInst::ICMP_SLT ||
      Latch.getSuccessor(0) != Index.getParent())
    return false;
  Step = dyn_cast<BinaryOperator>(Cmp->getOperand(0));
  End = Cmp->getOperand(1);
  if (!Step || Step->getOpcode() != Instruction::Add ||
      Step->getOperand(0) != &Index ||
      !PatternMatch::match(Step->getOperand(1), PatternMatch::m_One()) ||
      Index.getIncomingValueForBlock(Latch.getParent()) != Step)
    return false;
  for (User *U : Step->users())
    if (U != Cmp && U != &Index)
      return false;
  return Pixel->isLoopInvariant(End) && Cmp->hasOneUse();
}

// A phi's incoming value is stored to its slot at the end of the incoming
// block, which must then lead to the phi's block only.
void StripMiner::splitPhiEdges() {
  SmallVector<std::pair<BasicBlock *, BasicBlock *>, 8> Edges;
  for (BasicBlock *BB : Pixel->blocks()) {
    if (BB == Index.getParent() || !isa<PHINode>(BB->front()))
      continue;
    SmallPtrSet<BasicBlock *, 4> Seen;
    for (BasicBlock *Pred : predecessors(BB))
      if (Seen.insert(Pred).second &&
          Pred->getTerminator()->getNumSuccessors() > 1)
        Edges.push_back({Pred, BB});
  }
  for (auto [From, To] : Edges) {
    BasicBlock *Mid =
        BasicBlock::Create(Ctx, From->getName() + ".edge", &F, To);
    BranchInst::Create(To, Mid);
    From->getTerminator()->replaceSuccessorWith(To, Mid);
    for (PHINode &PN : To->phis()) {
      int First = -1;
      for (int K = PN.getNumIncomingValues() - 1; K >= 0; --K) {
        if (PN.getIncomingBlock(K) != From)
          continue;
        if (First >= 0)
          PN.removeIncomingValue(First, /*DeletePHIIfEmpty=*/false);
        First = K;
      }
      PN.setIncomingBlock(First, Mid);
    }
  }
}

BasicBlock *StripMiner::ownerOf(BasicBlock *BB) const {
  if (BasicBlock *U = RegionEntry.lookup(BB))
    return U;
  if (BasicBlock *U = HeadOwner.lookup(BB))
    return U;
  return nullptr;
}

/// The blocks under a varying branch, up to where its paths join.
static SmallVector<BasicBlock *, 8> regionBlocks(BasicBlock *U,
                                                 BasicBlock *Join) {
  SmallVector<BasicBlock *, 8> Blocks, Work(succ_begin(U), succ_end(U));
  SmallPtrSet<BasicBlock *, 16> Seen;
  while (!Work.empty()) {
    BasicBlock *R = Work.pop_back_val();
    if (R == Join || !Seen.insert(R).second)
      continue;
    Blocks.push_back(R);
    append_range(Work, successors(R));
  }
  return Blocks;
}

/// Marks what the not yet seen varying branches control: -1 if one cannot
/// be handled, else whether anything was new.
int StripMiner::markControlDependence(function_ref<void(Value *)> Mark) {
  int Changed = 0;
  for (BasicBlock *BB : Pixel->blocks()) {
    Instruction *T = BB->getTerminator();
    if (!Varying.count(T) || Regions.count(BB))
      continue;
    DomTreeNode *Node = PDT->getNode(BB);
    BasicBlock *Join =
        Node && Node->getIDom() ? Node->getIDom()->getBlock() : nullptr;
    if (!Join || !Pixel->contains(Join))
      return -1;
    Region &Rg = Regions[BB];
    Rg.Join = Join;
    Rg.Blocks = regionBlocks(BB, Join);
    for (BasicBlock *R : Rg.Blocks) {
      if (!Pixel->contains(R) || R == Index.getParent())
        return -1;
      for (Instruction &I : *R)
        Mark(&I);
    }
    for (PHINode &PN : Join->phis())
      Mark(&PN);
    Changed = 1;
  }
  return Changed;
}

/// Gives each block under an outermost varying branch to that branch's
/// block. A region must be entered through its branch only: where a
/// uniform branch jumps into one (`u || v` with u uniform), Widen is set to
/// the block whose branch must then be taken per lane too.
bool StripMiner::findRegions(BasicBlock *&Widen) {
  RegionEntry.clear();
  SmallPtrSet<BasicBlock *, 8> Nested;
  for (auto &[U, Rg] : Regions)
    for (BasicBlock *R : Rg.Blocks)
      if (Regions.count(R))
        Nested.insert(R);
  for (auto &[U, Rg] : Regions) {
    if (Nested.count(U))
      continue;
    for (BasicBlock *R : Rg.Blocks) {
      auto [It, New] = RegionEntry.try_emplace(R, U);
      if (!New && It->second != U)
        return false;
    }
  }
  for (auto [R, U] : RegionEntry)
    for (BasicBlock *Pred : predecessors(R)) {
      if (Pred == U || RegionEntry.lookup(Pred) == U)
        continue;
      // The nearest block above the jump that branches.
      DomTreeNode *Node = DT->getNode(Pred);
      while (Node && Node->getBlock()->getTerminator()->getNumSuccessors() < 2)
        Node = Node->getIDom();
      if (!Node || !Pixel->contains(Node->getBlock()) ||
          Varying.count(Node->getBlock()->getTerminator()))
        return false;
      Widen = Node->getBlock();
      return true;
    }
  return true;
}

bool StripMiner::classify() {
  // Memory: the strips reorder accesses across pixels, so what the loop
  // reads must not be what it writes; stores go to noalias planes.
  SmallPtrSet<const Value *, 16> Read, Written;
  for (BasicBlock *BB : Pixel->blocks())
    for (Instruction &I : *BB) {
      if (isa<DbgInfoIntrinsic>(I))
        continue;
      if (auto *L = dyn_cast<LoadInst>(&I)) {
        const Value *O = getUnderlyingObject(L->getPointerOperand());
        auto *G = dyn_cast<GlobalVariable>(O);
        if (!L->isSimple() ||
            !(isa<Argument>(O) || isa<AllocaInst>(O) || (G && G->isConstant())))
          return false;
        Read.insert(O);
      } else if (auto *S = dyn_cast<StoreInst>(&I)) {
        auto *A =
            dyn_cast<Argument>(getUnderlyingObject(S->getPointerOperand()));
        if (!S->isSimple() || !A || !A->hasNoAliasAttr())
          return false;
        Written.insert(A);
      } else if (auto *CB = dyn_cast<CallBase>(&I)) {
        if (!isa<CallInst>(CB) || !CB->doesNotAccessMemory() ||
            !CB->willReturn())
          return false;
      } else if (I.mayHaveSideEffects()) {
        return false;
      }
    }
  for (const Value *O : Read)
    if (Written.count(O))
      return false;

  // Varying values: data dependence on the pixel index, then control
  // dependence, until nothing changes.
  SmallVector<Value *, 64> Work;
  auto Mark = [&](Value *V) {
    if (Varying.insert(V).second)
      Work.push_back(V);
  };
  Mark(&Index);
  for (BasicBlock *BB : Pixel->blocks())
    for (Instruction &I : *BB)
      if (isa<StoreInst>(I))
        Mark(&I);
  while (true) {
    while (!Work.empty())
      for (User *U : Work.pop_back_val()->users()) {
        auto *I = dyn_cast<Instruction>(U);
        if (I && I != Step && Pixel->contains(I))
          Mark(I);
      }
    int New = markControlDependence(Mark);
    if (New < 0)
      return false;
    if (New)
      continue;
    BasicBlock *Widen = nullptr;
    if (!findRegions(Widen))
      return false;
    if (!Widen)
      break;
    Mark(Widen->getTerminator());
  }

  // The shader's loops keep uniform control: a varying branch and the
  // blocks it controls stay within one iteration of one loop, so that no
  // loop is entered, left or repeated per lane.
  for (auto &[U, Rg] : Regions) {
    if (RegionEntry.count(U))
      continue;
    if (RegionEntry.count(Rg.Join) ||
        LI->getLoopFor(Rg.Join) != LI->getLoopFor(U) ||
        LI->isLoopHeader(Rg.Join))
      return false;
  }
  for (auto [R, U] : RegionEntry)
    if (LI->getLoopFor(R) != LI->getLoopFor(U) || LI->isLoopHeader(R))
      return false;

  // What crosses lane loops must fit a slot, or be recomputed.
  auto Slotable = [](Type *T) {
    return T->isIntegerTy() || T->isFloatingPointTy() || T->isPointerTy();
  };
  auto RunOf = [&](BasicBlock *BB) {
    BasicBlock *U = ownerOf(BB);
    return U ? U : BB;
  };
  SmallPtrSet<BasicBlock *, 16> NeedsLoop;
  for (BasicBlock *BB : Pixel->blocks()) {
    if (RegionEntry.count(BB))
      continue;
    for (Instruction &I : *BB) {
      if (!Varying.count(&I) || &I == &Index)
        continue;
      if (auto *PN = dyn_cast<PHINode>(&I)) {
        if (!Slotable(PN->getType()))
          return false;
        Demoted.push_back(PN);
        for (unsigned K = 0; K < PN->getNumIncomingValues(); ++K) {
          Incoming[PN].push_back(
              {PN->getIncomingValue(K), PN->getIncomingBlock(K)});
          NeedsLoop.insert(RunOf(PN->getIncomingBlock(K)));
        }
        continue;
      }
      NeedsLoop.insert(BB);
    }
  }
  for (BasicBlock *BB : Pixel->blocks())
    for (Instruction &I : *BB)
      if (Varying.count(&I) && &I != &Index && recomputable(&I))
        Recomputed[&I].assign(I.op_begin(), I.op_end());
  for (BasicBlock *BB : Pixel->blocks())
    for (Instruction &I : *BB) {
      if (!Varying.count(&I) || &I == &Index || isa<PHINode>(I) ||
          I.getType()->isVoidTy())
        continue;
      BasicBlock *Own = RunOf(BB);
      for (Use &U : I.uses()) {
        auto *User = cast<Instruction>(U.getUser());
        BasicBlock *At = isa<PHINode>(User)
                             ? cast<PHINode>(User)->getIncomingBlock(U)
                             : User->getParent();
        if (!Pixel->contains(At))
          return false;
        if (RunOf(At) != Own && !Recomputed.count(&I) && !Slotable(I.getType()))
          return false;
      }
    }
  for (BasicBlock *BB : Pixel->blocks())
    if (NeedsLoop.count(BB))
      Owners.push_back(BB);
  return true;
}

// Address arithmetic and loads of read-only memory, computed in a lane
// loop of the uniform control flow (so for every lane), are recomputed
// where used rather than passed through a slot.
bool StripMiner::recomputable(Value *V, unsigned Depth) const {
  if (V == &Index)
    return true;
  auto *I = dyn_cast<Instruction>(V);
  if (!I || !Varying.count(I))
    return true;
  if (Depth > 4 || RegionEntry.count(I->getParent()) || isa<PHINode>(I))
    return false;
  bool Cheap = isa<GetElementPtrInst>(I) || isa<CastInst>(I) ||
               isa<LoadInst>(I) ||
               (isa<BinaryOperator>(I) && I->getType()->isIntegerTy());
  if (!Cheap)
    return false;
  for (Value *Op : I->operands())
    if (!recomputable(Op, Depth + 1))
      return false;
  return true;
}

void StripMiner::buildLaneLoop(BasicBlock *U) {
  Instruction *Term = U->getTerminator();
  bool Branches = Varying.count(Term);
  SmallVector<Instruction *, 32> Move;
  for (Instruction &I : *U)
    if (!isa<PHINode>(I) && &I != Term && Varying.count(&I))
      Move.push_back(&I);

  BasicBlock *Head =
      BasicBlock::Create(Ctx, U->getName() + ".lanes", &F, U->getNextNode());
  BasicBlock *Next = BasicBlock::Create(Ctx, U->getName() + ".lanes.next", &F,
                                        Head->getNextNode());
  BasicBlock *Tail;
  if (!Branches) {
    Tail = U->splitBasicBlock(Term, U->getName() + ".strip");
    U->getTerminator()->setSuccessor(0, Head);
    Tail->moveAfter(Next);
  } else {
    // The varying branch and the blocks under it run inside the lane loop;
    // their way out to the join goes through its latch.
    const Region &Rg = Regions.find(U)->second;
    BasicBlock *Join = Rg.Join;
    Tail = BasicBlock::Create(Ctx, U->getName() + ".strip", &F,
                              Next->getNextNode());
    BranchInst::Create(Join, Tail);
    Term->removeFromParent();
    for (BasicBlock *S : successors(Term))
      S->replacePhiUsesWith(U, Head);
    Term->replaceSuccessorWith(Join, Next);
    for (BasicBlock *R : Rg.Blocks)
      R->getTerminator()->replaceSuccessorWith(Join, Next);
    BranchInst::Create(Head, U);
  }

  IRBuilder<> B(Head);
  Type *I64 = Type::getInt64Ty(Ctx);
  PHINode *Lane = B.CreatePHI(I64, 2, "lane");
  auto *PixelIdx = cast<Instruction>(
      B.CreateAdd(&Index, Lane, "pixel", /*HasNUW=*/true, /*HasNSW=*/true));
  for (Instruction *I : Move) {
    I->removeFromParent();
    I->insertInto(Head, Head->end());
  }
  if (Branches) {
    Term->insertInto(Head, Head->end());
    Move.push_back(Term);
  } else {
    BranchInst::Create(Next, Head);
  }

  B.SetInsertPoint(Next);
  Value *LaneNext = B.CreateAdd(Lane, ConstantInt::get(I64, 1), "lane.next",
                                /*HasNUW=*/true, /*HasNSW=*/true);
  BranchInst *Back =
      B.CreateCondBr(B.CreateICmpULT(LaneNext, Out.Lanes), Head, Tail);
  foldTailWhenVectorized(*Back);
  Lane->addIncoming(ConstantInt::get(I64, 0), U);
  Lane->addIncoming(LaneNext, Next);

  LaneLoop &LL = Loops[U];
  LL.Head = Head;
  LL.Lane = Lane;
  LL.Cursor = PixelIdx;
  LL.Local[&Index] = PixelIdx;
  LL.Moved = std::move(Move);
  HeadOwner[Head] = U;
  Out.LaneLoops.insert(Head);
}

AllocaInst *StripMiner::slotOf(Instruction *I) {
  AllocaInst *&Slot = Slots[I];
  if (Slot)
    return Slot;
  Type *T = I->getType()->isIntegerTy(1) ? Type::getInt8Ty(Ctx) : I->getType();
  IRBuilder<> B(&*F.getEntryBlock().getFirstInsertionPt());
  Slot = B.CreateAlloca(ArrayType::get(T, StripWidth), nullptr,
                        I->getName() + ".slot");
  return Slot;
}

void StripMiner::storeToSlot(Value *V, AllocaInst *Slot, BasicBlock *Owner,
                             Instruction *Before) {
  IRBuilder<> B(Before);
  if (V->getType()->isIntegerTy(1))
    V = B.CreateZExt(V, B.getInt8Ty());
  B.CreateStore(V, B.CreateInBoundsGEP(Slot->getAllocatedType(), Slot,
                                       {B.getInt64(0), Loops[Owner].Lane}));
}

/// V as the lane loop of Owner sees it: itself when uniform or computed in
/// that loop, else recomputed or reloaded from its slot there.
Value *StripMiner::valueIn(Value *V, BasicBlock *Owner) {
  auto *I = dyn_cast<Instruction>(V);
  if (!I)
    return V;
  LaneLoop &LL = Loops[Owner];
  if (Value *Known = LL.Local.lookup(V))
    return Known;
  auto *PN = dyn_cast<PHINode>(I);
  bool IsDemoted = PN && Incoming.count(PN);
  if (!IsDemoted && (!Varying.count(I) || ownerOf(I->getParent()) == Owner))
    return V;
  Value *Result;
  IRBuilder<> B(LL.Cursor->getNextNode());
  if (auto It = Recomputed.find(I); It != Recomputed.end()) {
    Instruction *Copy = I->clone();
    Copy->setName(I->getName() + ".lane");
    for (unsigned K = 0; K < Copy->getNumOperands(); ++K)
      Copy->setOperand(K, valueIn(It->second[K], Owner));
    Copy->insertAfter(LL.Cursor);
    Result = Copy;
  } else {
    AllocaInst *Slot = slotOf(I);
    Value *Ptr = B.CreateInBoundsGEP(Slot->getAllocatedType(), Slot,
                                     {B.getInt64(0), LL.Lane});
    Result = B.CreateLoad(Slot->getAllocatedType()->getArrayElementType(), Ptr,
                          I->getName() + ".lane");
    if (I->getType()->isIntegerTy(1))
      Result = B.CreateTrunc(Result, I->getType());
  }
  LL.Cursor = cast<Instruction>(Result);
  LL.Local[V] = Result;
  return Result;
}

bool StripMiner::run() {
  LoopInfo FirstLI{DominatorTree(F)};
  Pixel = FirstLI.getLoopFor(Index.getParent());
  if (!Pixel || Pixel->getHeader() != Index.getParent() ||
      Pixel->getSubLoops().empty() || !matchLatch())
    return false;
  splitPhiEdges();
  DT = std::make_unique<DominatorTree>(F);
  PDT = std::make_unique<PostDominatorTree>(F);
  LI = std::make_unique<LoopInfo>(*DT);
  Pixel = LI->getLoopFor(Index.getParent());
  if (!classify())
    return false;

  // From here on the loop is rewritten. Variable locations would point
  // across lane loops; line locations stay.
  for (BasicBlock *BB : Pixel->blocks())
    for (Instruction &I : make_early_inc_range(*BB)) {
      I.dropDbgRecords();
      if (isa<DbgInfoIntrinsic>(I))
        I.eraseFromParent();
    }
  SmallVector<BasicBlock *, 32> Blocks(Pixel->blocks());

  BasicBlock *Header = Index.getParent();
  IRBuilder<> B(&*Header->getFirstInsertionPt());
  Type *I64 = Index.getType();
  Value *Width = ConstantInt::get(I64, StripWidth);
  Out.Lanes = B.CreateBinaryIntrinsic(Intrinsic::smin, B.CreateSub(End, &Index),
                                      Width, nullptr, "lanes");
  Step->setOperand(1, Width);

  for (BasicBlock *U : Owners)
    buildLaneLoop(U);

  // Every instruction of a lane loop reads its operands there.
  for (BasicBlock *BB : Blocks) {
    BasicBlock *Owner = RegionEntry.lookup(BB);
    if (!Owner)
      continue;
    for (Instruction &I : *BB)
      for (unsigned K = 0; K < I.getNumOperands(); ++K)
        I.setOperand(K, valueIn(I.getOperand(K), Owner));
  }
  for (BasicBlock *U : Owners)
    for (Instruction *I : Loops[U].Moved)
      for (unsigned K = 0; K < I->getNumOperands(); ++K)
        I->setOperand(K, valueIn(I->getOperand(K), U));
  // A demoted phi's incoming value is stored at the end of its block.
  for (PHINode *PN : Demoted) {
    AllocaInst *Slot = slotOf(PN);
    for (auto [V, From] : Incoming[PN]) {
      BasicBlock *Owner = RegionEntry.lookup(From);
      Instruction *Before;
      if (Owner) {
        Before = From->getTerminator();
      } else {
        Owner = From;
        Before = Loops[From].Head->getTerminator();
      }
      storeToSlot(valueIn(V, Owner), Slot, Owner, Before);
    }
  }
  // Varying values read in another lane loop are stored where computed.
  for (auto &[I, Slot] : Slots) {
    if (auto *PN = dyn_cast<PHINode>(I); PN && Incoming.count(PN))
      continue;
    BasicBlock *Owner = ownerOf(I->getParent());
    Instruction *After = isa<PHINode>(I)
                             ? &*I->getParent()->getFirstInsertionPt()
                             : I->getNextNode();
    storeToSlot(I, Slot, Owner, After);
  }
  for (PHINode *PN : Demoted) {
    PN->replaceAllUsesWith(PoisonValue::get(PN->getType()));
    PN->eraseFromParent();
  }
  return true;
}

} // namespace

void foldTailWhenVectorized(BranchInst &Latch) {
  LLVMContext &Ctx = Latch.getContext();
  MDNode *Predicate = MDNode::get(
      Ctx, {MDString::get(Ctx, "llvm.loop.vectorize.predicate.enable"),
            ConstantAsMetadata::get(ConstantInt::getTrue(Ctx))});
  MDNode *LoopID = MDNode::getDistinct(Ctx, {nullptr, Predicate});
  LoopID->replaceOperandWith(0, LoopID);
  Latch.setMetadata(LLVMContext::MD_loop, LoopID);
}

bool stripMinePixelLoop(PHINode &Index, BranchInst &Latch, PixelStrips &Out) {
  return StripMiner(Index, Latch, Out).run();
}

PreservedAnalyses PixelStripsPass::run(Function &F,
                                       FunctionAnalysisManager &AM) {
  SmallVector<std::pair<PHINode *, BranchInst *>, 2> Candidates;
  for (Loop *L : AM.getResult<LoopAnalysis>(F)) {
    BasicBlock *Latch = L->getLoopLatch();
    auto *Br =
        dyn_cast_or_null<BranchInst>(Latch ? Latch->getTerminator() : nullptr);
    auto *Cmp = Br && Br->isConditional()
                    ? dyn_cast<ICmpInst>(Br->getCondition())
                    : nullptr;
    auto *Next = Cmp ? dyn_cast<BinaryOperator>(Cmp->getOperand(0)) : nullptr;
    auto *Index = Next ? dyn_cast<PHINode>(Next->getOperand(0)) : nullptr;
    if (Index && Index->getParent() == L->getHeader())
      Candidates.push_back({Index, Br});
  }
  for (auto [Index, Latch] : Candidates) {
    PixelStrips Out;
    stripMinePixelLoop(*Index, *Latch, Out);
  }
  return Candidates.empty() ? PreservedAnalyses::all()
                            : PreservedAnalyses::none();
}

} // namespace shaderjit
