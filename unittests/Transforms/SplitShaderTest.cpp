//===- SplitShaderTest.cpp - Rules of SplitShader.cpp ---------------------===//
///
/// \file
/// The loader and reader steps of lib/Transforms/SplitShader.cpp (the
/// paper's Figures 5 and 6): the loader is the whole function (it shades
/// the first frame) plus stores of exactly the cache values, where they are
/// defined or at their speculation anchor; the reader keeps no static code,
/// loads the cache values where they were defined, and returns only the
/// colour components that depend on P; branches the reader needs appear in
/// both. Then the invariant of docs/specialization.md on small functions
/// with branches and loops, run with shaderjit's JIT: the loader gives the
/// original's result, and a reader after it the original's result, bit for
/// bit, whatever the loader's and the reader's values of P.
///
//===----------------------------------------------------------------------===//

#include "PassTestUtil.h"
#include "JIT/JIT.h"
#include "Transforms/SplitShader.h"

#include "llvm/Analysis/LoopInfo.h"
#include "llvm/IR/Dominators.h"
#include "llvm/IR/Instructions.h"

#include <cstring>

using namespace llvm;
using namespace shaderjit;
using namespace shaderjit::unittest;

namespace {

std::string str(const Function &Fn) {
  std::string S;
  raw_string_ostream OS(S);
  Fn.print(OS);
  return OS.str();
}

class SplitShaderTest : public PassTest {
protected:
  Function *Loader = nullptr;
  Function *Reader = nullptr;
  CacheLayout Layout;

  /// Splits @test into @test.loader and @test.reader.
  bool split() {
    Expected<SplitResult> R =
        splitShader(*F, fam(), "test.loader", "test.reader");
    if (!R) {
      ADD_FAILURE() << toString(R.takeError());
      return false;
    }
    Loader = R->Loader;
    Reader = R->Reader;
    Layout = std::move(R->Layout);
    return true;
  }

  static unsigned count(Function *Fn,
                        function_ref<bool(const Instruction &)> Pred) {
    unsigned N = 0;
    for (const Instruction &I : instructions(*Fn))
      N += Pred(I);
    return N;
  }
  /// K for an address `gep T, (load (gep ptr, %planes, K)), %pixel`, or -1.
  static int planeIndex(Value *Addr) {
    auto *Elem = dyn_cast<GetElementPtrInst>(Addr);
    auto *Base = Elem ? dyn_cast<LoadInst>(Elem->getPointerOperand()) : nullptr;
    auto *Slot = Base ? dyn_cast<GetElementPtrInst>(Base->getPointerOperand())
                      : nullptr;
    auto *K = Slot ? dyn_cast<ConstantInt>(Slot->getOperand(1)) : nullptr;
    return K ? int(K->getZExtValue()) : -1;
  }
  static bool hasLoop(Function *Fn) {
    DominatorTree DT(*Fn);
    LoopInfo LI(DT);
    return !LI.empty();
  }

  /// Checks every named instruction of @test against the split: all are in
  /// the loader, static ones not in the reader.
  void checkPartition() {
    const CachingInfo &CI = caching();
    for (Instruction &I : instructions(*F)) {
      if (!I.hasName())
        continue;
      EXPECT_TRUE(findInst(I.getName(), Loader))
          << "%" << I.getName().str() << " not in the loader";
      if (CI.classify(&I) == CacheClass::Static)
        EXPECT_FALSE(findInst(I.getName(), Reader))
            << "static %" << I.getName().str() << " in the reader";
    }
  }

  void verifyAll() {
    EXPECT_FALSE(verifyFunction(*F, &errs()));
    if (Loader)
      EXPECT_FALSE(verifyFunction(*Loader, &errs()));
    if (Reader)
      EXPECT_FALSE(verifyFunction(*Reader, &errs()));
  }
};

// An independent branch with a cached value in each arm (sharing a plane),
// a cached condition, a speculated value under a dependent branch, a
// uniform value and a pixel cast.
const char *BranchesIR = R"(
declare double @llvm.pow.f64(double, double)
declare double @llvm.sqrt.f64(double)
define double @test(double "shaderjit.dependent" %p, double "shaderjit.pixel" %x, double %u) {
entry:
  %U = fmul double %u, %u
  %c = fcmp ogt double %x, 0.0
  br i1 %c, label %left, label %right
left:
  %A = call double @llvm.sqrt.f64(double %x)
  %A2 = fmul double %A, %p
  br label %mid
right:
  %B = fmul double %x, %x
  %B1 = fadd double %B, %U
  %B2 = call double @llvm.pow.f64(double %B1, double %p)
  br label %mid
mid:
  %m = phi double [ %A2, %left ], [ %B2, %right ]
  %d = fcmp olt double %p, 1.0
  br i1 %d, label %dep, label %exit
dep:
  %S = fadd double %x, 3.0
  %S1 = fmul double %S, %S
  %S2 = fmul double %S1, %m
  br label %exit
exit:
  %R = phi double [ %S2, %dep ], [ %m, %mid ]
  %R2 = fadd double %R, %U
  ret double %R2
}
)";

TEST_F(SplitShaderTest, LoaderIsTheShaderAndStoresExactlyTheCache) {
  ASSERT_TRUE(parse(BranchesIR));
  ASSERT_TRUE(split());
  const CachingInfo &CI = caching();
  ASSERT_EQ(CI.cacheValues().size(), 4u); // %c, %A, %B1, %S1
  // It returns the shader's own result.
  auto *Ret = cast<ReturnInst>(findBlock("exit", Loader)->getTerminator());
  EXPECT_EQ(Ret->getReturnValue(), findInst("R2", Loader));
  auto IsStore = [](const Instruction &I) { return isa<StoreInst>(I); };
  EXPECT_EQ(count(Loader, IsStore), CI.cacheValues().size());
  // Its only loads read the plane table.
  EXPECT_EQ(count(Loader,
                  [](const Instruction &I) {
                    return isa<LoadInst>(I) &&
                           !I.getName().starts_with("plane");
                  }),
            0u);
  // The dependent branch on %d stays: the loader computes the colour.
  BasicBlock *Mid = findBlock("mid", Loader);
  ASSERT_TRUE(Mid);
  EXPECT_TRUE(cast<BranchInst>(Mid->getTerminator())->isConditional());
  EXPECT_TRUE(findBlock("dep", Loader));
  checkPartition();
  verifyAll();
}

TEST_F(SplitShaderTest, ReaderHasNoStaticCodeAndLoadsTheCache) {
  ASSERT_TRUE(parse(BranchesIR));
  ASSERT_TRUE(split());
  const CachingInfo &CI = caching();
  auto IsStore = [](const Instruction &I) { return isa<StoreInst>(I); };
  EXPECT_EQ(count(Reader, IsStore), 0u);
  for (Instruction *V : CI.cacheValues()) {
    EXPECT_FALSE(findInst(V->getName(), Reader)) << V->getName().str();
    EXPECT_TRUE(findInst((V->getName() + ".cached").str(), Reader))
        << V->getName().str();
  }
  EXPECT_FALSE(findInst("B", Reader)) << "static subexpression in the reader";
  EXPECT_TRUE(findInst("U", Reader)) << "uniform operand not recomputed";
  checkPartition();
  verifyAll();
}

TEST_F(SplitShaderTest, ReaderReturnsOnlyTheDependentComponents) {
  ASSERT_TRUE(parse(testIR("one-dependent-channel.ll")));
  ASSERT_TRUE(split());
  auto *Ret = cast<ReturnInst>(Reader->getEntryBlock().getTerminator());
  auto *Colour = dyn_cast<InsertValueInst>(Ret->getReturnValue());
  ASSERT_TRUE(Colour) << str(*Reader);
  EXPECT_EQ(Colour->getIndices()[0], 1u);
  EXPECT_EQ(Colour->getInsertedValueOperand(), findInst("G", Reader));
  EXPECT_TRUE(isa<PoisonValue>(Colour->getAggregateOperand()));
  // The loader returns all three.
  auto *LRet = cast<ReturnInst>(Loader->getEntryBlock().getTerminator());
  EXPECT_EQ(LRet->getReturnValue(), findInst("D", Loader));
  verifyAll();
}

TEST_F(SplitShaderTest, CachedValueIsLoadedInItsDefiningBlock) {
  ASSERT_TRUE(parse(BranchesIR));
  ASSERT_TRUE(split());
  Instruction *Load = findInst("A.cached", Reader);
  ASSERT_TRUE(Load);
  EXPECT_EQ(Load->getParent()->getName(), "left");
  Instruction *LoadB = findInst("B1.cached", Reader);
  ASSERT_TRUE(LoadB);
  EXPECT_EQ(LoadB->getParent()->getName(), "right");
  // The loader stores %A in %left too.
  Instruction *A = findInst("A", Loader);
  ASSERT_TRUE(A);
  bool StoredInBlock = false;
  for (User *U : A->users())
    if (auto *S = dyn_cast<StoreInst>(U))
      StoredInBlock |= S->getParent() == A->getParent() &&
                       planeIndex(S->getPointerOperand()) ==
                           int(Layout.PlaneOf.lookup(inst("A")));
  EXPECT_TRUE(StoredInBlock);
  auto *LoadA = cast<LoadInst>(Load);
  EXPECT_EQ(planeIndex(LoadA->getPointerOperand()),
            int(Layout.PlaneOf.lookup(inst("A"))));
  // Exclusive arms: one plane.
  EXPECT_EQ(Layout.PlaneOf.lookup(inst("A")),
            Layout.PlaneOf.lookup(inst("B1")));
  verifyAll();
}

TEST_F(SplitShaderTest, CachedConditionKeepsTheBranchInBoth) {
  ASSERT_TRUE(parse(BranchesIR));
  ASSERT_TRUE(split());
  auto *LBr = dyn_cast<BranchInst>(&Loader->getEntryBlock().back());
  auto *RBr = dyn_cast<BranchInst>(&Reader->getEntryBlock().back());
  ASSERT_TRUE(LBr && LBr->isConditional());
  ASSERT_TRUE(RBr && RBr->isConditional());
  EXPECT_EQ(LBr->getCondition()->getName(), "c");
  // The reader branches on the loaded byte truncated back to i1.
  auto *Trunc = dyn_cast<TruncInst>(RBr->getCondition());
  ASSERT_TRUE(Trunc);
  auto *Load = dyn_cast<LoadInst>(Trunc->getOperand(0));
  ASSERT_TRUE(Load);
  EXPECT_EQ(Load->getName(), "c.cached");
  EXPECT_TRUE(Load->getType()->isIntegerTy(8));
  EXPECT_EQ(Layout.Planes[Layout.PlaneOf.lookup(inst("c"))].ElemBytes, 1u);
  verifyAll();
}

TEST_F(SplitShaderTest, SpeculatedValueIsStoredAtItsAnchor) {
  ASSERT_TRUE(parse(BranchesIR));
  ASSERT_TRUE(split());
  ASSERT_TRUE(caching().isSpeculated(inst("S1")));
  ASSERT_EQ(caching().storeBlock(inst("S1")), block("mid"));
  // The loader computes %S and %S1 again at the end of %mid and stores
  // the copy of %S1 there.
  BasicBlock *Mid = findBlock("mid", Loader);
  ASSERT_TRUE(Mid);
  StoreInst *Store = nullptr;
  for (Instruction &I : *Mid)
    if (auto *SI = dyn_cast<StoreInst>(&I))
      Store = SI;
  ASSERT_TRUE(Store) << str(*Loader);
  auto *Spec = dyn_cast<Instruction>(Store->getValueOperand());
  ASSERT_TRUE(Spec) << str(*Loader);
  EXPECT_EQ(Spec->getParent(), Mid);
  EXPECT_EQ(Spec->getOpcode(), Instruction::FMul);
  auto *SpecS = dyn_cast<Instruction>(Spec->getOperand(0));
  ASSERT_TRUE(SpecS);
  EXPECT_EQ(SpecS->getParent(), Mid);
  EXPECT_EQ(SpecS->getOpcode(), Instruction::FAdd);
  EXPECT_EQ(Spec->getOperand(1), SpecS);
  EXPECT_EQ(planeIndex(Store->getPointerOperand()),
            int(Layout.PlaneOf.lookup(inst("S1"))));
  // The dependent region keeps its own %S1 in the loader (the colour)...
  Instruction *S1 = findInst("S1", Loader);
  ASSERT_TRUE(S1);
  EXPECT_EQ(S1->getParent()->getName(), "dep");
  // ...and the reader loads the value inside it.
  Instruction *Load = findInst("S1.cached", Reader);
  ASSERT_TRUE(Load);
  EXPECT_EQ(Load->getParent()->getName(), "dep");
  verifyAll();
}

// Regression (was a bug in lib/Transforms/SplitShader.cpp, buildLoader step 2): the clones of
// a speculation chain are named "<name>.spec" with setName and then
// inserted with IRBuilder::Insert(Copy), whose default Name "" renames them
// back to nothing: the loader shows %7, %8 instead of %S.spec, %S1.spec.
// Fix: B.Insert(Copy, I->getName() + ".spec"). Cosmetic (IR dumps,
// --explain), not a correctness problem.
TEST_F(SplitShaderTest, SpeculatedClonesKeepTheirNames) {
  ASSERT_TRUE(parse(BranchesIR));
  ASSERT_TRUE(split());
  EXPECT_TRUE(findInst("S.spec", Loader)) << str(*Loader);
  EXPECT_TRUE(findInst("S1.spec", Loader)) << str(*Loader);
  verifyAll();
}

const char *IndependentLoopIR = R"(
define double @test(double "shaderjit.dependent" %p, double "shaderjit.pixel" %x, double %u) {
entry:
  br label %loop
loop:
  %i = phi i32 [ 0, %entry ], [ %i1, %loop ]
  %acc = phi double [ %x, %entry ], [ %B, %loop ]
  %B = fmul double %acc, 1.25
  %B1 = fadd double %B, %x
  %i1 = add i32 %i, 1
  %cmp = icmp slt i32 %i1, 5
  br i1 %cmp, label %loop, label %exit
exit:
  %A = phi double [ %B1, %loop ]
  %C = fmul double %A, %p
  ret double %C
}
)";

TEST_F(SplitShaderTest, IndependentLoopRunsOnlyInTheLoader) {
  ASSERT_TRUE(parse(IndependentLoopIR));
  ASSERT_TRUE(split());
  ASSERT_EQ(classOf("A"), CacheClass::Cache);
  EXPECT_TRUE(hasLoop(Loader));
  EXPECT_FALSE(hasLoop(Reader));
  EXPECT_FALSE(findInst("acc", Reader));
  EXPECT_FALSE(findInst("B", Reader));
  EXPECT_TRUE(findInst("A.cached", Reader));
  EXPECT_EQ(count(Reader, [](const Instruction &I) { return isa<PHINode>(I); }),
            0u);
  checkPartition();
  verifyAll();
}

TEST_F(SplitShaderTest, SplitShaderPassAddsLoaderAndReader) {
  ASSERT_TRUE(parse(R"(
define double @test(double "shaderjit.dependent" %p, double "shaderjit.pixel" %x, double %u) {
entry:
  %B = fmul double %x, %x
  %A = fmul double %B, %p
  ret double %A
}
define double @plain(double %p, double "shaderjit.pixel" %x) {
entry:
  %A = fmul double %x, %p
  ret double %A
}
)"));
  FunctionPassManager FPM;
  ASSERT_FALSE(bool(AM->PB.parsePassPipeline(FPM, "shaderjit-split")));
  FPM.run(*F, fam());
  FPM.run(*M->getFunction("plain"), fam());
  Loader = M->getFunction("test.loader");
  Reader = M->getFunction("test.reader");
  ASSERT_TRUE(Loader);
  ASSERT_TRUE(Reader);
  EXPECT_EQ(Loader->arg_size(), F->arg_size() + 2);
  EXPECT_TRUE(Loader->getArg(3)->getType()->isPointerTy());
  EXPECT_TRUE(Loader->getArg(4)->getType()->isIntegerTy(64));
  EXPECT_EQ(Reader->getFunctionType(), Loader->getFunctionType());
  EXPECT_EQ(Reader->getReturnType(), F->getReturnType());
  EXPECT_FALSE(M->getFunction("plain.loader"));
  EXPECT_FALSE(M->getFunction("plain.reader"));
  verifyAll();
}

TEST_F(SplitShaderTest, SeveralReturnsAreAnError) {
  ASSERT_TRUE(parse(testIR("several-returns.ll")));
  Expected<SplitResult> R =
      splitShader(*F, fam(), "test.loader", "test.reader");
  ASSERT_FALSE(bool(R));
  EXPECT_NE(toString(R.takeError()).find("several returns"), std::string::npos);
  EXPECT_FALSE(verifyFunction(*F, &errs()));
}

// Regression (was a bug in lib/Transforms/SplitShader.cpp, buildLoader/buildReader): on an error
// the half-built clone stays in F's module. splitShader erases the loader
// when the reader fails, but neither builder erases its own clone when it
// fails (several returns, a skipped-region phi, or a failed verification;
// in the last case the module the specializer then compiles holds a
// function that does not verify). Expected: no @test.loader or
// @test.reader after a failed split; before the fix: @test.loader remains.
TEST_F(SplitShaderTest, FailedSplitLeavesNoFunctionsBehind) {
  ASSERT_TRUE(parse(testIR("several-returns.ll")));
  Expected<SplitResult> R =
      splitShader(*F, fam(), "test.loader", "test.reader");
  ASSERT_FALSE(bool(R));
  consumeError(R.takeError());
  EXPECT_FALSE(M->getFunction("test.loader"));
  EXPECT_FALSE(M->getFunction("test.reader"));
  EXPECT_EQ(M->size(), 1u);
  EXPECT_FALSE(verifyFunction(*F, &errs()));
}

// Regression (lib/Analysis/CachingAnalysis.cpp step 1, unreachable from the
// dialect, whose only side effect becomes the return value): a side effect
// is Dynamic ("computed by the cache reader"), but only the return seeded
// the reader-live set, so a store that fed no returned value was deleted
// from the reader. Expected: the reader keeps the store (and the branch
// controlling it); the loader, a whole run of the shader, has it once too.
TEST_F(SplitShaderTest, ReaderKeepsSideEffects) {
  ASSERT_TRUE(parse(R"(
@out = global double 0.0
define double @test(double "shaderjit.dependent" %p, double "shaderjit.pixel" %x, double %u) {
entry:
  %c = fcmp ogt double %p, 0.0
  br i1 %c, label %then, label %join
then:
  store double %x, ptr @out
  br label %join
join:
  ret double %x
}
)"));
  ASSERT_EQ(caching().classify(&block("then")->front()), CacheClass::Dynamic);
  ASSERT_TRUE(split());
  auto IsStore = [](const Instruction &I) {
    return isa<StoreInst>(I) && I.getOperand(1)->getName() == "out";
  };
  EXPECT_EQ(count(Reader, IsStore), 1u) << str(*Reader);
  EXPECT_EQ(count(Loader, IsStore), 1u) << str(*Loader);
  verifyAll();
}

//===----------------------------------------------------------------------===//
// Loader then reader against the original, compiled by shaderjit's JIT.
//===----------------------------------------------------------------------===//

class SplitShaderRunTest : public SplitShaderTest {
protected:
  using ShadeFn = double (*)(double, double, double);
  using SplitFn = double (*)(double, double, double, void **, int64_t);

  /// Splits @test(double p, double x, double u), compiles the three
  /// functions and checks, for every loader value P0 and reader value P1 of
  /// %p, that the loader gives the original's result with P0 and the reader
  /// after it the original's result with P1 on every pixel X, bit for bit.
  void checkBitExact(StringRef IR, ArrayRef<double> Xs, ArrayRef<double> Ps,
                     double U, bool ExpectCache = true) {
    ASSERT_TRUE(parse(IR));
    ASSERT_TRUE(split());
    verifyAll();
    Loader->setLinkage(GlobalValue::ExternalLinkage);
    Reader->setLinkage(GlobalValue::ExternalLinkage);
    CacheLayout L = std::move(Layout);
    if (ExpectCache)
      EXPECT_FALSE(L.Planes.empty()) << "nothing cached: a weak test";
    AM->clear();
    F = Loader = Reader = nullptr;
    Expected<JITEngine &> E = JITEngine::get();
    ASSERT_TRUE(bool(E)) << toString(E.takeError());
    auto Code = E->compile(std::move(M), std::move(Ctx),
                           {"test", "test.loader", "test.reader"},
                           MathMode::Exact);
    ASSERT_TRUE(bool(Code)) << toString(Code.takeError());
    auto Original = reinterpret_cast<ShadeFn>((*Code)->symbols()[0]);
    auto Load = reinterpret_cast<SplitFn>((*Code)->symbols()[1]);
    auto Read = reinterpret_cast<SplitFn>((*Code)->symbols()[2]);

    std::vector<std::vector<unsigned char>> Planes;
    std::vector<void *> Table;
    for (const CachePlane &P : L.Planes)
      Planes.emplace_back(Xs.size() * P.ElemBytes, 0xA5);
    for (auto &P : Planes)
      Table.push_back(P.data());
    unsigned Mismatches = 0;
    for (double P0 : Ps) {
      for (size_t K = 0; K < Xs.size(); ++K) {
        double Want = Original(P0, Xs[K], U);
        double Got = Load(P0, Xs[K], U, Table.data(), int64_t(K));
        if (std::memcmp(&Want, &Got, sizeof(double)) != 0 &&
            ++Mismatches <= 5)
          ADD_FAILURE() << "loader p=" << P0 << ", x=" << Xs[K]
                        << ": original " << Want << ", loader " << Got;
      }
      for (double P1 : Ps)
        for (size_t K = 0; K < Xs.size(); ++K) {
          double Want = Original(P1, Xs[K], U);
          double Got = Read(P1, Xs[K], U, Table.data(), int64_t(K));
          if (std::memcmp(&Want, &Got, sizeof(double)) != 0 &&
              ++Mismatches <= 5)
            ADD_FAILURE() << "loader p=" << P0 << ", reader p=" << P1
                          << ", x=" << Xs[K] << ": original " << Want
                          << ", split " << Got;
        }
    }
    EXPECT_EQ(Mismatches, 0u);
  }
};

const double Xs[] = {-3.5, -1.0, -0.0, 0.0, 0.3, 1.0, 1.7, 2.5, 9.25};
const double Ps[] = {-2.0, 0.0, 0.5, 1.0, 2.9, 4.5};

TEST_F(SplitShaderRunTest, BranchesBitExact) {
  checkBitExact(BranchesIR, Xs, Ps, /*U=*/0.75);
}

TEST_F(SplitShaderRunTest, IndependentLoopBitExact) {
  checkBitExact(IndependentLoopIR, Xs, Ps, /*U=*/0.75);
}

TEST_F(SplitShaderRunTest, DivergentLoopWithInvariantBitExact) {
  // A dependent trip count, a speculated loop-invariant %A, a dependent
  // accumulator, and an independent branch inside the loop.
  checkBitExact(R"(
define double @test(double "shaderjit.dependent" %p, double "shaderjit.pixel" %x, double %u) {
entry:
  %n = fptosi double %p to i32
  br label %loop
loop:
  %i = phi i32 [ 0, %entry ], [ %i1, %latch ]
  %acc = phi double [ %p, %entry ], [ %B, %latch ]
  %A = fmul double %x, 1.5
  %c = fcmp ogt double %x, 0.5
  br i1 %c, label %then, label %latch
then:
  %T = fadd double %x, %u
  br label %latch
latch:
  %v = phi double [ %T, %then ], [ %A, %loop ]
  %B = fadd double %acc, %v
  %i1 = add i32 %i, 1
  %cmp = icmp slt i32 %i1, %n
  br i1 %cmp, label %loop, label %exit
exit:
  %R = phi double [ %B, %latch ]
  ret double %R
}
)",
                Xs, Ps, /*U=*/0.75);
}

TEST_F(SplitShaderRunTest, LoopInsideIndependentBranchBitExact) {
  checkBitExact(R"(
define double @test(double "shaderjit.dependent" %p, double "shaderjit.pixel" %x, double %u) {
entry:
  %c = fcmp ogt double %x, 0.0
  br i1 %c, label %pre, label %join
pre:
  br label %loop
loop:
  %i = phi i32 [ 0, %pre ], [ %i1, %loop ]
  %acc = phi double [ 1.0, %pre ], [ %B, %loop ]
  %B = fmul double %acc, %x
  %i1 = add i32 %i, 1
  %e = icmp slt i32 %i1, 3
  br i1 %e, label %loop, label %done
done:
  %A = phi double [ %B, %loop ]
  %D = fmul double %A, %p
  br label %join
join:
  %R = phi double [ %D, %done ], [ %u, %entry ]
  %d = fcmp ogt double %p, 1.0
  br i1 %d, label %more, label %exit
more:
  %M = fadd double %R, %x
  br label %exit
exit:
  %S = phi double [ %M, %more ], [ %R, %join ]
  ret double %S
}
)",
                Xs, Ps, /*U=*/0.75);
}

TEST_F(SplitShaderRunTest, DependentBranchInsideIndependentLoopBitExact) {
  checkBitExact(R"(
define double @test(double "shaderjit.dependent" %p, double "shaderjit.pixel" %x, double %u) {
entry:
  %X2 = fmul double %x, %x
  br label %loop
loop:
  %i = phi i32 [ 0, %entry ], [ %i1, %latch ]
  %acc = phi double [ 0.0, %entry ], [ %acc1, %latch ]
  %fi = sitofp i32 %i to double
  %t = fmul double %X2, %fi
  %c = fcmp ogt double %p, %fi
  br i1 %c, label %then, label %latch
then:
  %s = fadd double %X2, %u
  %s1 = fmul double %s, %t
  br label %latch
latch:
  %v = phi double [ %s1, %then ], [ %t, %loop ]
  %acc1 = fadd double %acc, %v
  %i1 = add i32 %i, 1
  %e = icmp slt i32 %i1, 4
  br i1 %e, label %loop, label %exit
exit:
  %R = phi double [ %acc1, %latch ]
  ret double %R
}
)",
                Xs, Ps, /*U=*/0.75);
}

TEST_F(SplitShaderRunTest, NestedRegionsBitExact) {
  // An independent branch inside a dependent one inside an independent
  // one, with cached, speculated and rematerialized values.
  checkBitExact(R"(
declare double @llvm.sqrt.f64(double)
define double @test(double "shaderjit.dependent" %p, double "shaderjit.pixel" %x, double %u) {
entry:
  %a = fcmp oge double %x, 0.0
  br i1 %a, label %outer, label %exit
outer:
  %O = call double @llvm.sqrt.f64(double %x)
  %b = fcmp olt double %p, 2.0
  br i1 %b, label %dep, label %odone
dep:
  %d = fcmp ogt double %O, 1.0
  br i1 %d, label %big, label %small
big:
  %G = fmul double %O, %p
  br label %ddone
small:
  %H = fadd double %O, 0.5
  %H1 = fmul double %H, %H
  br label %ddone
ddone:
  %D = phi double [ %G, %big ], [ %H1, %small ]
  %D1 = fmul double %D, %p
  br label %odone
odone:
  %E = phi double [ %D1, %ddone ], [ %O, %outer ]
  br label %exit
exit:
  %R = phi double [ %E, %odone ], [ %u, %entry ]
  ret double %R
}
)",
                Xs, Ps, /*U=*/0.75);
}

// Regression (DependenceAnalysisTest.LcssaPhiLeavingDivergentLoopIsDependent):
// the LCSSA phi %A leaves a loop whose trip count depends on %p, so it is
// dependent and nothing can be cached; the loader once cached the value of
// its single iteration.
TEST_F(SplitShaderRunTest, RunsLcssaDivergentLoopBitExact) {
  checkBitExact(R"(
define double @test(double "shaderjit.dependent" %p, double "shaderjit.pixel" %x, double %u) {
entry:
  %n = fptosi double %p to i32
  br label %loop
loop:
  %i = phi i32 [ 0, %entry ], [ %i1, %loop ]
  %acc = phi double [ %x, %entry ], [ %B, %loop ]
  %B = fmul double %acc, %x
  %i1 = add i32 %i, 1
  %cmp = icmp slt i32 %i1, %n
  br i1 %cmp, label %loop, label %exit
exit:
  %A = phi double [ %B, %loop ]
  %C = fmul double %A, %p
  ret double %C
}
)",
                Xs, Ps, /*U=*/0.75, /*ExpectCache=*/false);
}

// Regression (shaderjit-fuzz seed 804431 {p2}): %ph joins the dependent
// branch's arms with one value, so it is independent and the loader needs
// it, but the loader's jump from %entry straight to %t had no value for it,
// and the split gave up. The jump now carries that value, %v.
TEST_F(SplitShaderRunTest, RunsPhiOfOneValueAfterSkippedBranchBitExact) {
  checkBitExact(R"(
declare double @llvm.pow.f64(double, double)
define double @test(double "shaderjit.dependent" %p, double "shaderjit.pixel" %x, double %u) {
entry:
  %v = fmul double %x, %u
  %c = fcmp olt double %x, %p
  br i1 %c, label %a, label %b
a:
  br label %t
b:
  br label %t
t:
  %ph = phi double [ %v, %a ], [ %v, %b ]
  %q = phi double [ 1.0, %a ], [ 2.0, %b ]
  %w = call double @llvm.pow.f64(double %ph, double 1.5)
  %r = fmul double %w, %q
  ret double %r
}
)",
                Xs, Ps, /*U=*/0.75);
}

// Regression (DependenceAnalysisTest.HeaderPhiSelectedByDependentBackEdges):
// %R was cached with the value the loader computed after jumping from
// %header straight to %b.
TEST_F(SplitShaderRunTest, RunsBackEdgeSelectedHeaderPhiBitExact) {
  checkBitExact(testIR("back-edge-join.ll"), Xs, Ps, /*U=*/0.75,
                /*ExpectCache=*/false);
}

} // namespace
