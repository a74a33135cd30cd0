//===- SplitShaderTest.cpp - Loader then reader against the original ------===//
///
/// \file
/// The invariant of docs/specialization.md for lib/Transforms/SplitShader.cpp
/// on small functions with branches and loops, run with shaderjit's JIT: the
/// loader gives the original's result, and a reader after it the original's
/// result, bit for bit, whatever the loader's and the reader's values of P.
/// What the loader and reader look like is the lit suite's
/// (test/Transforms/SplitShader/).
///
//===----------------------------------------------------------------------===//

#include "Transforms/SplitShader.h"
#include "JIT/JIT.h"
#include "PassTestUtil.h"

#include <cstring>

using namespace llvm;
using namespace shaderjit;
using namespace shaderjit::unittest;

namespace {

class SplitShaderRunTest : public PassTest {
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

  /// The split changed the module: the original and both new functions
  /// must verify.
  void verifyAll() {
    EXPECT_FALSE(verifyFunction(*F, &errs()));
    EXPECT_FALSE(verifyFunction(*Loader, &errs()));
    EXPECT_FALSE(verifyFunction(*Reader, &errs()));
  }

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
    auto Code =
        E->compile(std::move(M), std::move(Ctx),
                   {"test", "test.loader", "test.reader"}, MathMode::Exact);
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
        if (std::memcmp(&Want, &Got, sizeof(double)) != 0 && ++Mismatches <= 5)
          ADD_FAILURE() << "loader p=" << P0 << ", x=" << Xs[K] << ": original "
                        << Want << ", loader " << Got;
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
  checkBitExact(testIR("Transforms/SplitShader/branches.ll"), Xs, Ps,
                /*U=*/0.75);
}

TEST_F(SplitShaderRunTest, IndependentLoopBitExact) {
  checkBitExact(testIR("Transforms/SplitShader/independent-loop.ll"), Xs, Ps,
                /*U=*/0.75);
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

// Regression (test/Analysis/Dependence/divergent-loop-lcssa-exit.ll):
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

// Regression (test/Analysis/Dependence/back-edge-join.ll):
// %R was cached with the value the loader computed after jumping from
// %header straight to %b.
TEST_F(SplitShaderRunTest, RunsBackEdgeSelectedHeaderPhiBitExact) {
  checkBitExact(testIR("Analysis/Dependence/back-edge-join.ll"), Xs, Ps,
                /*U=*/0.75,
                /*ExpectCache=*/false);
}

} // namespace
