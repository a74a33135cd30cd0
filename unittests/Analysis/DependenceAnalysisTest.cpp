//===- DependenceAnalysisTest.cpp - Rules of DependenceAnalysis.cpp -------===//
///
/// \file
/// One test per rule of lib/Analysis/DependenceAnalysis.cpp (the paper's
/// section 3.1 on SSA): data dependence, pure calls and constant tables
/// (rule 1), phis at the joins of dependent branches (rule 2), divergent
/// loops and values leaving them (rule 3), controlled blocks (rule 4), and
/// parameter sets of several arguments.
///
//===----------------------------------------------------------------------===//

#include "PassTestUtil.h"

#include "llvm/Analysis/LoopInfo.h"

using namespace llvm;
using namespace shaderjit;
using namespace shaderjit::unittest;

namespace {

class DependenceAnalysisTest : public PassTest {};

TEST_F(DependenceAnalysisTest, DataDependenceThroughOperands) {
  ASSERT_TRUE(parse(R"(
define double @test(double "shaderjit.dependent" %p, double "shaderjit.pixel" %x, double %u) {
entry:
  %B = fadd double %x, %u
  %A = fmul double %B, %p
  %C = fadd double %A, 1.0
  ret double %C
}
)"));
  EXPECT_TRUE(deps().isDependent(arg("p")));
  EXPECT_FALSE(deps().isDependent(arg("x")));
  EXPECT_TRUE(isDep("A"));
  EXPECT_FALSE(isDep("B"));
  EXPECT_TRUE(isDep("C"));
  EXPECT_FALSE(deps().isControlled(block("entry")));
  EXPECT_FALSE(verifyFunction(*F, &errs()));
}

TEST_F(DependenceAnalysisTest, PhiAtDependentJoinIsDependent) {
  // Both incoming values are independent; which one arrives depends on P.
  ASSERT_TRUE(parse(R"(
define double @test(double "shaderjit.dependent" %p, double "shaderjit.pixel" %x, double %u) {
entry:
  %c = fcmp ogt double %p, 0.0
  br i1 %c, label %then, label %join
then:
  %B = fmul double %x, %x
  br label %join
join:
  %A = phi double [ %B, %then ], [ %u, %entry ]
  ret double %A
}
)"));
  EXPECT_TRUE(isDep("A"));
  EXPECT_FALSE(isDep("B"));
  EXPECT_TRUE(deps().isControlled(block("then")));
  EXPECT_FALSE(deps().isControlled(block("join")));
  EXPECT_FALSE(verifyFunction(*F, &errs()));
}

TEST_F(DependenceAnalysisTest, PhiAtIndependentJoinInsideDependentRegion) {
  // %A joins an independent branch nested in a dependent region: it is not
  // a join of the dependent branch, so it stays independent. %B at the
  // dependent branch's join is dependent.
  ASSERT_TRUE(parse(R"(
define double @test(double "shaderjit.dependent" %p, double "shaderjit.pixel" %x, double %u) {
entry:
  %c = fcmp ogt double %p, 0.0
  br i1 %c, label %region, label %exit
region:
  %d = fcmp ogt double %x, 0.0
  br i1 %d, label %left, label %right
left:
  br label %inner
right:
  br label %inner
inner:
  %A = phi double [ %x, %left ], [ %u, %right ]
  br label %exit
exit:
  %B = phi double [ %A, %inner ], [ 0.0, %entry ]
  ret double %B
}
)"));
  EXPECT_FALSE(isDep("A"));
  EXPECT_FALSE(isDep("d"));
  EXPECT_TRUE(isDep("B"));
  for (StringRef BB : {"region", "left", "right", "inner"})
    EXPECT_TRUE(deps().isControlled(block(BB))) << BB.str();
  EXPECT_FALSE(deps().isControlled(block("exit")));
  EXPECT_FALSE(verifyFunction(*F, &errs()));
}

TEST_F(DependenceAnalysisTest, IndependentBranchControlsNothing) {
  ASSERT_TRUE(parse(R"(
define double @test(double "shaderjit.dependent" %p, double "shaderjit.pixel" %x, double %u) {
entry:
  %c = fcmp ogt double %x, %u
  br i1 %c, label %then, label %join
then:
  br label %join
join:
  %A = phi double [ %x, %then ], [ %u, %entry ]
  %B = fmul double %A, %p
  ret double %B
}
)"));
  EXPECT_FALSE(isDep("A"));
  EXPECT_FALSE(isDep("c"));
  EXPECT_FALSE(deps().isControlled(block("then")));
  EXPECT_TRUE(isDep("B"));
  EXPECT_FALSE(verifyFunction(*F, &errs()));
}

TEST_F(DependenceAnalysisTest, DependentTripCountMakesLoopDivergent) {
  ASSERT_TRUE(parse(testIR("divergent-loop-plain-use.ll")));
  auto &LI = fam().getResult<LoopAnalysis>(*F);
  Loop *L = LI.getLoopFor(block("loop"));
  ASSERT_TRUE(L);
  EXPECT_TRUE(deps().isDivergent(L));
  EXPECT_TRUE(deps().isControlled(block("loop")));
  EXPECT_FALSE(deps().isControlled(block("entry")));
  EXPECT_FALSE(deps().isControlled(block("exit")));
  EXPECT_TRUE(isDep("cmp"));
  // Each iteration's values do not depend on P; how many ran does.
  EXPECT_FALSE(isDep("B"));
  EXPECT_FALSE(isDep("i"));
  EXPECT_TRUE(isDep("A"));
  EXPECT_FALSE(verifyFunction(*F, &errs()));
}

// Regression (was a bug in lib/Analysis/DependenceAnalysis.cpp, rule 3): the same loop in LCSSA
// form, as canonical modules are (Canonicalize.cpp runs LCSSAPass). The
// value leaves the loop through `%A = phi [ %B, %loop ]` in %exit; for a
// phi operand the code tests the *incoming block* (%loop), which is inside
// the loop, so the exit phi is never "a use outside the loop" and %A stays
// independent. %exit is not a join either (ControlRegions never counts the
// branch block itself). Expected: %A dependent; before the fix: independent, and
// the caching analysis then caches the one-iteration value the loader
// computes (see SplitShaderTest.RunsLcssaDivergentLoopBitExact).
TEST_F(DependenceAnalysisTest,
       LcssaPhiLeavingDivergentLoopIsDependent) {
  ASSERT_TRUE(parse(testIR("divergent-loop-lcssa-exit.ll")));
  auto &LI = fam().getResult<LoopAnalysis>(*F);
  EXPECT_TRUE(deps().isDivergent(LI.getLoopFor(block("loop"))));
  EXPECT_TRUE(isDep("A"));
  EXPECT_TRUE(isDep("C"));
  EXPECT_FALSE(verifyFunction(*F, &errs()));
}

TEST_F(DependenceAnalysisTest, ExitInDependentRegionMakesLoopDivergent) {
  // Neither exit test depends on P, but which of them runs does: both
  // exiting blocks lie in the region of the dependent branch in the loop.
  ASSERT_TRUE(parse(R"(
define double @test(double "shaderjit.dependent" %p, double "shaderjit.pixel" %x, double %u) {
entry:
  br label %header
header:
  %i = phi i32 [ 0, %entry ], [ %i1, %a ], [ %i1, %b ]
  %i1 = add i32 %i, 1
  %c = fcmp ogt double %p, %x
  br i1 %c, label %a, label %b
a:
  %e = icmp slt i32 %i1, 8
  br i1 %e, label %header, label %exit
b:
  %f = icmp slt i32 %i1, 6
  br i1 %f, label %header, label %exit
exit:
  %A = add i32 %i1, 0
  %R = sitofp i32 %A to double
  ret double %R
}
)"));
  auto &LI = fam().getResult<LoopAnalysis>(*F);
  EXPECT_TRUE(deps().isDivergent(LI.getLoopFor(block("header"))));
  for (StringRef BB : {"header", "a", "b"})
    EXPECT_TRUE(deps().isControlled(block(BB))) << BB.str();
  EXPECT_FALSE(deps().isControlled(block("exit")));
  // The header is a join of its own dependent branch (both arms come back
  // to it), and, as in LLVM's UniformityInfo, a phi there whose incoming
  // values are not all one value is dependent: the counter too.
  EXPECT_TRUE(isDep("i1"));
  EXPECT_TRUE(isDep("e"));
  EXPECT_TRUE(isDep("A"));
  EXPECT_FALSE(verifyFunction(*F, &errs()));
}

// Regression (was a bug in lib/Analysis/ControlRegions.cpp step 2, used by DependenceAnalysis
// rules 2 and 3): the dependent branch ends the loop header %A lives in, and
// its two arms come back to the header on different back edges. The walk of
// step 2 never enters the branch block, so the header is not a join and %A
// (1.0 after %a, %x after %b) is not sync-dependent; and the exiting block
// %b is the branch's IPD, so not in its region, and the loop is not
// divergent although its trip count depends on %p. Expected: %A, %R
// dependent, loop divergent; before the fix: all independent, %R is cached, and the
// loader (which jumps from %header straight to %b) caches a wrong value (see
// SplitShaderTest.RunsBackEdgeSelectedHeaderPhiBitExact).
TEST_F(DependenceAnalysisTest,
       HeaderPhiSelectedByDependentBackEdges) {
  ASSERT_TRUE(parse(testIR("back-edge-join.ll")));
  auto &LI = fam().getResult<LoopAnalysis>(*F);
  EXPECT_TRUE(isDep("A"));
  EXPECT_TRUE(isDep("R"));
  EXPECT_TRUE(deps().isDivergent(LI.getLoopFor(block("header"))));
  EXPECT_FALSE(verifyFunction(*F, &errs()));
}

TEST_F(DependenceAnalysisTest, IndependentLoopIsNotDivergent) {
  ASSERT_TRUE(parse(testIR("independent-loop-lcssa-exit.ll")));
  auto &LI = fam().getResult<LoopAnalysis>(*F);
  EXPECT_FALSE(deps().isDivergent(LI.getLoopFor(block("loop"))));
  EXPECT_FALSE(deps().isControlled(block("loop")));
  EXPECT_FALSE(isDep("A"));
  EXPECT_TRUE(isDep("C"));
  EXPECT_FALSE(verifyFunction(*F, &errs()));
}

TEST_F(DependenceAnalysisTest, PureIntrinsicsDependOnOperandsOnly) {
  ASSERT_TRUE(parse(R"(
declare double @llvm.pow.f64(double, double)
declare double @llvm.sqrt.f64(double)
define double @test(double "shaderjit.dependent" %p, double "shaderjit.pixel" %x, double %u) {
entry:
  %A = call double @llvm.pow.f64(double %x, double %u)
  %B = call double @llvm.sqrt.f64(double %p)
  %C = call double @llvm.sqrt.f64(double %A)
  %D = fadd double %B, %C
  ret double %D
}
)"));
  EXPECT_FALSE(isDep("A"));
  EXPECT_TRUE(isDep("B"));
  EXPECT_FALSE(isDep("C"));
  EXPECT_FALSE(verifyFunction(*F, &errs()));
}

TEST_F(DependenceAnalysisTest, UnknownCallIsConservativelyDependent) {
  ASSERT_TRUE(parse(R"(
declare double @external(double)
define double @test(double "shaderjit.dependent" %p, double "shaderjit.pixel" %x, double %u) {
entry:
  %A = call double @external(double %x)
  %B = fadd double %A, %x
  ret double %B
}
)"));
  EXPECT_TRUE(isDep("A"));
  EXPECT_TRUE(isDep("B"));
  EXPECT_FALSE(verifyFunction(*F, &errs()));
}

TEST_F(DependenceAnalysisTest, ConstantTableLoadDependsOnAddressOnly) {
  ASSERT_TRUE(parse(R"(
@table = internal constant [4 x double]
    [double 1.0, double 2.0, double 3.0, double 4.0]
@mutable = internal global [4 x double] zeroinitializer
define double @test(double "shaderjit.dependent" %p, i32 "shaderjit.pixel" %k, double %u) {
entry:
  %kk = and i32 %k, 3
  %gx = getelementptr inbounds [4 x double], ptr @table, i32 0, i32 %kk
  %A = load double, ptr %gx
  %pk = fptosi double %p to i32
  %pkk = and i32 %pk, 3
  %gp = getelementptr inbounds [4 x double], ptr @table, i32 0, i32 %pkk
  %B = load double, ptr %gp
  %gm = getelementptr inbounds [4 x double], ptr @mutable, i32 0, i32 %kk
  %C = load double, ptr %gm
  %s = fadd double %A, %B
  %t = fadd double %s, %C
  ret double %t
}
)"));
  EXPECT_FALSE(isDep("A"));
  EXPECT_TRUE(isDep("B"));
  EXPECT_TRUE(isDep("C")) << "a load from writable memory is dependent";
  EXPECT_FALSE(verifyFunction(*F, &errs()));
}

TEST_F(DependenceAnalysisTest, SideEffectUnderDependentControlIsDependent) {
  ASSERT_TRUE(parse(R"(
@out = internal global double 0.0
declare void @trace(double)
define double @test(double "shaderjit.dependent" %p, double "shaderjit.pixel" %x, double %u) {
entry:
  %c = fcmp ogt double %p, 0.0
  br i1 %c, label %then, label %join
then:
  store double %x, ptr @out
  call void @trace(double %x)
  br label %join
join:
  ret double %x
}
)"));
  ASSERT_TRUE(deps().isControlled(block("then")));
  auto It = block("then")->begin();
  Instruction *Store = &*It++;
  Instruction *Call = &*It;
  ASSERT_TRUE(isa<StoreInst>(Store));
  ASSERT_TRUE(isa<CallInst>(Call));
  EXPECT_TRUE(deps().isDependent(Store));
  EXPECT_TRUE(deps().isDependent(Call));
  EXPECT_FALSE(verifyFunction(*F, &errs()));
}

TEST_F(DependenceAnalysisTest, TwoParameterSetIsUnionOfDependence) {
  ASSERT_TRUE(parse(R"(
define double @test(double "shaderjit.dependent" %p, double "shaderjit.dependent" %q, double %r, double "shaderjit.pixel" %x) {
entry:
  %A = fmul double %p, %x
  %B = fmul double %q, %x
  %C = fmul double %r, %x
  %c = fcmp ogt double %q, 0.0
  br i1 %c, label %then, label %join
then:
  br label %join
join:
  %D = phi double [ %C, %then ], [ %x, %entry ]
  %s = fadd double %A, %B
  %t = fadd double %s, %D
  ret double %t
}
)"));
  EXPECT_TRUE(isDep("A"));
  EXPECT_TRUE(isDep("B"));
  EXPECT_FALSE(isDep("C"));
  EXPECT_TRUE(isDep("D"));
  EXPECT_FALSE(deps().isDependent(arg("r")));
  EXPECT_FALSE(verifyFunction(*F, &errs()));
}

TEST_F(DependenceAnalysisTest, ThreeParameterSetIsUnionOfDependence) {
  ASSERT_TRUE(parse(R"(
define double @test(double "shaderjit.dependent" %p, double "shaderjit.dependent" %q, double "shaderjit.dependent" %r, double %v, double "shaderjit.pixel" %x) {
entry:
  %A = fmul double %r, %x
  %B = fmul double %v, %x
  %c = fcmp ogt double %r, %x
  br i1 %c, label %then, label %join
then:
  br label %join
join:
  %C = phi double [ %B, %then ], [ %x, %entry ]
  %D = fadd double %p, %q
  %s = fadd double %A, %C
  %t = fadd double %s, %D
  ret double %t
}
)"));
  EXPECT_TRUE(isDep("A"));
  EXPECT_FALSE(isDep("B"));
  EXPECT_TRUE(isDep("C"));
  EXPECT_TRUE(isDep("D"));
  EXPECT_TRUE(deps().isControlled(block("then")));
  EXPECT_FALSE(verifyFunction(*F, &errs()));
}

TEST_F(DependenceAnalysisTest, VaryingAnalysisSeedsWithPixelInputs) {
  ASSERT_TRUE(parse(R"(
define double @test(double "shaderjit.dependent" %p, double "shaderjit.pixel" %x, double %u) {
entry:
  %A = fmul double %x, %u
  %B = fmul double %u, %u
  %c = fcmp ogt double %x, 0.0
  br i1 %c, label %then, label %join
then:
  br label %join
join:
  %C = phi double [ %B, %then ], [ 2.0, %entry ]
  %D = fadd double %C, %A
  ret double %D
}
)"));
  EXPECT_TRUE(varying().isDependent(inst("A")));
  EXPECT_FALSE(varying().isDependent(inst("B")));
  EXPECT_TRUE(varying().isDependent(inst("C")));
  EXPECT_FALSE(deps().isDependent(inst("C")));
  EXPECT_FALSE(verifyFunction(*F, &errs()));
}

TEST_F(DependenceAnalysisTest, PrinterPassThroughPipeline) {
  ASSERT_TRUE(parse(R"(
define double @test(double "shaderjit.dependent" %p, double "shaderjit.pixel" %x, double %u) {
entry:
  %c = fcmp ogt double %p, 0.0
  br i1 %c, label %then, label %join
then:
  br label %join
join:
  %A = phi double [ %x, %then ], [ %u, %entry ]
  ret double %A
}
)"));
  FunctionPassManager FPM;
  EXPECT_FALSE(bool(AM->PB.parsePassPipeline(FPM, "print<shaderjit-deps>")));
  ModulePassManager MPM;
  Error E = AM->PB.parsePassPipeline(MPM, "function(print<shaderjit-nope>)");
  EXPECT_TRUE(bool(E));
  consumeError(std::move(E));

  // The registered pass prints to stdout.
  testing::internal::CaptureStdout();
  FPM.run(*F, fam());
  outs().flush();
  std::string Piped = testing::internal::GetCapturedStdout();
  EXPECT_NE(Piped.find("Dependence for function 'test' on {%p}"),
            std::string::npos)
      << Piped;

  std::string Out;
  raw_string_ostream OS(Out);
  DependenceAnalysisPrinterPass(OS).run(*F, fam());
  OS.flush();
  EXPECT_NE(Out.find("Dependence for function 'test' on {%p}"),
            std::string::npos)
      << Out;
  EXPECT_NE(Out.find("then (controlled):"), std::string::npos) << Out;
  EXPECT_NE(Out.find("  dependent    %A = phi"), std::string::npos) << Out;
  EXPECT_NE(Out.find("independent  br label %join"), std::string::npos) << Out;
  EXPECT_EQ(Out.find("join (controlled)"), std::string::npos) << Out;
  EXPECT_FALSE(verifyFunction(*F, &errs()));
}

} // namespace
