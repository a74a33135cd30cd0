//===- CachingAnalysisTest.cpp - Rules of CachingAnalysis.cpp -------------===//
///
/// \file
/// One test per rule of lib/Analysis/CachingAnalysis.cpp (the paper's
/// section 3.2; docs/specialization.md): what is Cache (step 3), what the
/// reader recomputes instead (3a-3d), speculation out of dependent control,
/// uniform hoisting, maximality and the paper's footnote 1, and the final
/// Uniform/Static split (step 4).
///
//===----------------------------------------------------------------------===//

#include "PassTestUtil.h"

using namespace llvm;
using namespace shaderjit;
using namespace shaderjit::unittest;

namespace {

class CachingAnalysisTest : public PassTest {};

TEST_F(CachingAnalysisTest, DependentValuesAreDynamicAndReaderLive) {
  ASSERT_TRUE(parse(R"(
define double @test(double "shaderjit.dependent" %p, double "shaderjit.pixel" %x, double %u) {
entry:
  %A = fmul double %p, %p
  %B = fadd double %A, 1.0
  ret double %B
}
)"));
  EXPECT_EQ(classOf("A"), CacheClass::Dynamic);
  EXPECT_EQ(classOf("B"), CacheClass::Dynamic);
  EXPECT_TRUE(caching().isReaderLive(inst("A")));
  EXPECT_FALSE(caching().isRematerialized(inst("A")));
  EXPECT_TRUE(caching().cacheValues().empty());
  EXPECT_FALSE(verifyFunction(*F, &errs()));
}

TEST_F(CachingAnalysisTest, ValueUnderIndependentBranchIsCachedInItsBlock) {
  ASSERT_TRUE(parse(R"(
define double @test(double "shaderjit.dependent" %p, double "shaderjit.pixel" %x, double %u) {
entry:
  %c = fcmp ogt double %x, 0.0
  br i1 %c, label %then, label %join
then:
  %A = fmul double %x, %x
  %B = fmul double %A, %p
  br label %join
join:
  %C = phi double [ %B, %then ], [ 0.0, %entry ]
  ret double %C
}
)"));
  const CachingInfo &CI = caching();
  EXPECT_EQ(CI.classify(inst("A")), CacheClass::Cache);
  EXPECT_TRUE(CI.isCached(inst("A")));
  EXPECT_FALSE(CI.isSpeculated(inst("A")));
  EXPECT_EQ(CI.storeBlock(inst("A")), block("then"));
  EXPECT_FALSE(CI.isReaderLive(inst("A")));
  EXPECT_EQ(CI.classify(inst("B")), CacheClass::Dynamic);
  EXPECT_EQ(CI.classify(inst("C")), CacheClass::Dynamic);
  EXPECT_FALSE(verifyFunction(*F, &errs()));
}

TEST_F(CachingAnalysisTest, BranchConditionTheReaderNeedsIsCached) {
  ASSERT_TRUE(parse(testIR("cached-branch-condition.ll")));
  const CachingInfo &CI = caching();
  EXPECT_EQ(CI.classify(inst("A")), CacheClass::Cache);
  EXPECT_TRUE(inst("A")->getType()->isIntegerTy(1));
  EXPECT_TRUE(CI.isReaderLive(block("entry")->getTerminator()));
  ASSERT_EQ(CI.cacheValues().size(), 1u);
  EXPECT_EQ(CI.cacheValues()[0], inst("A"));
  EXPECT_FALSE(verifyFunction(*F, &errs()));
}

TEST_F(CachingAnalysisTest, UniformBranchConditionIsRecomputed) {
  ASSERT_TRUE(parse(R"(
define double @test(double "shaderjit.dependent" %p, double "shaderjit.pixel" %x, double %u) {
entry:
  %A = fcmp ogt double %u, 0.0
  br i1 %A, label %then, label %join
then:
  %B = fmul double %p, %x
  br label %join
join:
  %C = phi double [ %B, %then ], [ %p, %entry ]
  ret double %C
}
)"));
  const CachingInfo &CI = caching();
  EXPECT_EQ(CI.classify(inst("A")), CacheClass::Uniform);
  EXPECT_FALSE(CI.isCached(inst("A")));
  EXPECT_TRUE(CI.isReaderLive(inst("A")));
  EXPECT_TRUE(CI.isReaderLive(block("entry")->getTerminator()));
  EXPECT_TRUE(CI.cacheValues().empty());
  EXPECT_FALSE(verifyFunction(*F, &errs()));
}

TEST_F(CachingAnalysisTest, UniformValueIsNeverCached) {
  // %A depends only on a non-P parameter: the reader recomputes it even
  // though dynamic code uses it.
  ASSERT_TRUE(parse(R"(
declare double @llvm.sqrt.f64(double)
define double @test(double "shaderjit.dependent" %p, double "shaderjit.pixel" %x, double %u) {
entry:
  %B = fmul double %u, %u
  %A = call double @llvm.sqrt.f64(double %B)
  %C = fmul double %A, %p
  %D = fmul double %C, %x
  ret double %D
}
)"));
  const CachingInfo &CI = caching();
  EXPECT_EQ(CI.classify(inst("A")), CacheClass::Uniform);
  EXPECT_EQ(CI.classify(inst("B")), CacheClass::Uniform);
  EXPECT_TRUE(CI.isReaderLive(inst("A")));
  EXPECT_TRUE(CI.isReaderLive(inst("B")));
  EXPECT_TRUE(CI.cacheValues().empty());
  EXPECT_FALSE(verifyFunction(*F, &errs()));
}

TEST_F(CachingAnalysisTest, CachedValuesAreMaximal) {
  // (a + b) * p with a, b per pixel: only a + b is cached.
  ASSERT_TRUE(parse(R"(
define double @test(double "shaderjit.dependent" %p, double "shaderjit.pixel" %x, double "shaderjit.pixel" %y) {
entry:
  %B = fmul double %x, %x
  %C = fmul double %y, %y
  %A = fadd double %B, %C
  %D = fmul double %A, %p
  ret double %D
}
)"));
  const CachingInfo &CI = caching();
  EXPECT_EQ(CI.classify(inst("A")), CacheClass::Cache);
  EXPECT_EQ(CI.classify(inst("B")), CacheClass::Static);
  EXPECT_EQ(CI.classify(inst("C")), CacheClass::Static);
  EXPECT_FALSE(CI.isReaderLive(inst("B")));
  ASSERT_EQ(CI.cacheValues().size(), 1u);
  EXPECT_EQ(CI.cacheValues()[0], inst("A"));
  EXPECT_FALSE(verifyFunction(*F, &errs()));
}

TEST_F(CachingAnalysisTest, SubexpressionWithItsOwnDynamicUserIsCached) {
  // The paper's footnote 1: %B is part of the cached %A but also used by
  // dynamic code directly, so it is cached too.
  ASSERT_TRUE(parse(R"(
define double @test(double "shaderjit.dependent" %p, double "shaderjit.pixel" %x, double "shaderjit.pixel" %y) {
entry:
  %B = fmul double %x, %x
  %A = fadd double %B, %y
  %C = fmul double %A, %p
  %D = fmul double %B, %p
  %E = fadd double %C, %D
  ret double %E
}
)"));
  const CachingInfo &CI = caching();
  EXPECT_EQ(CI.classify(inst("A")), CacheClass::Cache);
  EXPECT_EQ(CI.classify(inst("B")), CacheClass::Cache);
  EXPECT_EQ(CI.cacheValues().size(), 2u);
  EXPECT_FALSE(verifyFunction(*F, &errs()));
}

TEST_F(CachingAnalysisTest, SpeculatesSafeValueOutOfDependentBranch) {
  ASSERT_TRUE(parse(R"(
define double @test(double "shaderjit.dependent" %p, double "shaderjit.pixel" %x, double %u) {
entry:
  %c = fcmp ogt double %p, 0.0
  br i1 %c, label %then, label %join
then:
  %B = fadd double %x, 1.0
  %A = fmul double %B, %x
  %D = fmul double %A, %p
  br label %join
join:
  %C = phi double [ %D, %then ], [ 0.0, %entry ]
  ret double %C
}
)"));
  const CachingInfo &CI = caching();
  ASSERT_TRUE(CI.dependence().isControlled(block("then")));
  EXPECT_EQ(CI.classify(inst("A")), CacheClass::Cache);
  EXPECT_TRUE(CI.isSpeculated(inst("A")));
  EXPECT_EQ(CI.storeBlock(inst("A")), block("entry"));
  ArrayRef<Instruction *> Chain = CI.speculationChain(inst("A"));
  ASSERT_EQ(Chain.size(), 2u);
  EXPECT_EQ(Chain[0], inst("B"));
  EXPECT_EQ(Chain[1], inst("A"));
  EXPECT_EQ(CI.classify(inst("B")), CacheClass::Static);
  EXPECT_FALSE(verifyFunction(*F, &errs()));
}

TEST_F(CachingAnalysisTest, RefusesToSpeculateTrappingDivision) {
  ASSERT_TRUE(parse(R"(
define double @test(double "shaderjit.dependent" %p, i32 "shaderjit.pixel" %i, double %u) {
entry:
  %c = fcmp ogt double %p, 0.0
  br i1 %c, label %then, label %join
then:
  %A = sdiv i32 100, %i
  %B = sitofp i32 %A to double
  %D = fmul double %B, %p
  br label %join
join:
  %C = phi double [ %D, %then ], [ 0.0, %entry ]
  ret double %C
}
)"));
  const CachingInfo &CI = caching();
  EXPECT_EQ(CI.classify(inst("A")), CacheClass::Dynamic);
  EXPECT_TRUE(CI.isRematerialized(inst("A")));
  EXPECT_TRUE(CI.isReaderLive(inst("A")));
  EXPECT_NE(CI.rematerializeReason(inst("A")).find("speculate"),
            StringRef::npos);
  EXPECT_EQ(CI.classify(inst("B")), CacheClass::Dynamic);
  EXPECT_FALSE(CI.isSpeculated(inst("A")));
  EXPECT_TRUE(CI.cacheValues().empty());
  EXPECT_FALSE(verifyFunction(*F, &errs()));
}

TEST_F(CachingAnalysisTest, RefusesToSpeculatePhi) {
  ASSERT_TRUE(parse(R"(
define double @test(double "shaderjit.dependent" %p, double "shaderjit.pixel" %x, double %u) {
entry:
  %c = fcmp ogt double %p, 0.0
  br i1 %c, label %region, label %join
region:
  %d = fcmp ogt double %x, 1.0
  br i1 %d, label %left, label %inner
left:
  br label %inner
inner:
  %A = phi double [ %x, %left ], [ %u, %region ]
  %B = fmul double %A, %p
  br label %join
join:
  %C = phi double [ %B, %inner ], [ 0.0, %entry ]
  ret double %C
}
)"));
  const CachingInfo &CI = caching();
  ASSERT_FALSE(CI.dependence().isDependent(inst("A")));
  EXPECT_EQ(CI.classify(inst("A")), CacheClass::Dynamic);
  EXPECT_TRUE(CI.isRematerialized(inst("A")));
  // The reader now needs the independent branch %A selects by; %d itself
  // is under dependent control but safe to speculate.
  EXPECT_TRUE(CI.isReaderLive(block("region")->getTerminator()));
  EXPECT_EQ(CI.classify(inst("d")), CacheClass::Cache);
  EXPECT_TRUE(CI.isSpeculated(inst("d")));
  EXPECT_FALSE(verifyFunction(*F, &errs()));
}

TEST_F(CachingAnalysisTest, CastOfPixelInputIsRematerialized) {
  ASSERT_TRUE(parse(R"(
define double @test(double "shaderjit.dependent" %p, i32 "shaderjit.pixel" %i, double %u) {
entry:
  %A = sitofp i32 %i to double
  %B = fmul double %A, %p
  ret double %B
}
)"));
  const CachingInfo &CI = caching();
  EXPECT_EQ(CI.classify(inst("A")), CacheClass::Dynamic);
  EXPECT_TRUE(CI.isRematerialized(inst("A")));
  EXPECT_NE(CI.rematerializeReason(inst("A")).find("cast"), StringRef::npos);
  EXPECT_TRUE(CI.cacheValues().empty());
  EXPECT_FALSE(verifyFunction(*F, &errs()));
}

TEST_F(CachingAnalysisTest, AggregatesAreNeverCached) {
  // The dependent select of two colours keeps the return from splitting
  // into components: the reader computes both aggregates.
  ASSERT_TRUE(parse(R"(
define { double, double, double } @test(double "shaderjit.dependent" %p, double "shaderjit.pixel" %x, double %u) {
entry:
  %B = fmul double %x, %x
  %A = insertvalue { double, double, double } poison, double %B, 0
  %C = insertvalue { double, double, double } %A, double %x, 1
  %c = fcmp ogt double %p, 0.0
  %D = select i1 %c, { double, double, double } %A, { double, double, double } %C
  ret { double, double, double } %D
}
)"));
  const CachingInfo &CI = caching();
  EXPECT_EQ(CI.readerChannels(), 0b111u);
  EXPECT_TRUE(CI.returnComponents().empty());
  EXPECT_EQ(CI.classify(inst("A")), CacheClass::Dynamic);
  EXPECT_TRUE(CI.isRematerialized(inst("A")));
  EXPECT_NE(CI.rematerializeReason(inst("A")).find("scalar"), StringRef::npos);
  EXPECT_EQ(CI.classify(inst("B")), CacheClass::Cache);
  ASSERT_EQ(CI.cacheValues().size(), 1u);
}

TEST_F(CachingAnalysisTest, OnlyDependentColourComponentsAreReaderLive) {
  ASSERT_TRUE(parse(testIR("one-dependent-channel.ll")));
  const CachingInfo &CI = caching();
  // Green alone depends on %p: red (%B) and blue (%x) are the loader's.
  EXPECT_EQ(CI.readerChannels(), 0b010u);
  ASSERT_EQ(CI.returnComponents().size(), 3u);
  EXPECT_EQ(CI.returnComponents()[1], inst("G"));
  EXPECT_TRUE(CI.isReaderLive(inst("G")));
  for (const char *N : {"A", "C", "D"})
    EXPECT_FALSE(CI.isReaderLive(inst(N))) << N;
  // %B is cached for %G, not for the red channel.
  EXPECT_EQ(CI.classify(inst("B")), CacheClass::Cache);
  ASSERT_EQ(CI.cacheValues().size(), 1u);
}

TEST_F(CachingAnalysisTest, AColourIndependentOfPNeedsNoReaderWork) {
  ASSERT_TRUE(parse(R"(
define { double, double, double } @test(double "shaderjit.dependent" %p, double "shaderjit.pixel" %x, double %u) {
entry:
  %B = fmul double %x, %u
  %A = insertvalue { double, double, double } { double 0.0, double 0.0, double 1.0 }, double %B, 0
  ret { double, double, double } %A
}
)"));
  const CachingInfo &CI = caching();
  EXPECT_EQ(CI.readerChannels(), 0u);
  EXPECT_TRUE(CI.cacheValues().empty());
  EXPECT_FALSE(CI.isReaderLive(inst("B")));
}

TEST_F(CachingAnalysisTest, IndependentLoopResultIsCached) {
  ASSERT_TRUE(parse(testIR("independent-loop-lcssa-exit.ll")));
  const CachingInfo &CI = caching();
  EXPECT_EQ(CI.classify(inst("A")), CacheClass::Cache);
  EXPECT_EQ(CI.classify(inst("B")), CacheClass::Static);
  EXPECT_EQ(CI.classify(inst("acc")), CacheClass::Static);
  EXPECT_FALSE(CI.isReaderLive(block("loop")->getTerminator()));
  EXPECT_EQ(CI.cacheValues().size(), 1u);
  EXPECT_FALSE(verifyFunction(*F, &errs()));
}

TEST_F(CachingAnalysisTest, LoopVaryingValueIsNotCached) {
  // Rule 3d: %A changes every iteration of an independent loop whose body
  // the reader needs (the accumulation depends on P); one slot cannot hold
  // it.
  ASSERT_TRUE(parse(R"(
define double @test(double "shaderjit.dependent" %p, double "shaderjit.pixel" %x, double %u) {
entry:
  br label %loop
loop:
  %i = phi i32 [ 0, %entry ], [ %i1, %loop ]
  %acc = phi double [ 0.0, %entry ], [ %B, %loop ]
  %xi = phi double [ %x, %entry ], [ %A, %loop ]
  %A = fmul double %xi, %x
  %t = fmul double %A, %p
  %B = fadd double %acc, %t
  %i1 = add i32 %i, 1
  %cmp = icmp slt i32 %i1, 4
  br i1 %cmp, label %loop, label %exit
exit:
  %R = phi double [ %B, %loop ]
  ret double %R
}
)"));
  const CachingInfo &CI = caching();
  EXPECT_EQ(CI.classify(inst("A")), CacheClass::Dynamic);
  EXPECT_TRUE(CI.isRematerialized(inst("A")));
  EXPECT_NE(CI.rematerializeReason(inst("A")).find("loop"), StringRef::npos);
  EXPECT_EQ(CI.classify(inst("i")), CacheClass::Uniform);
  EXPECT_TRUE(CI.isReaderLive(block("loop")->getTerminator()));
  EXPECT_TRUE(CI.cacheValues().empty());
  EXPECT_FALSE(verifyFunction(*F, &errs()));
}

TEST_F(CachingAnalysisTest, LoopInvariantValueIsSpeculatedOutOfDivergentLoop) {
  ASSERT_TRUE(parse(R"(
define double @test(double "shaderjit.dependent" %p, double "shaderjit.pixel" %x, double %u) {
entry:
  %n = fptosi double %p to i32
  br label %loop
loop:
  %i = phi i32 [ 0, %entry ], [ %i1, %loop ]
  %acc = phi double [ %p, %entry ], [ %B, %loop ]
  %A = fmul double %x, %x
  %B = fadd double %acc, %A
  %i1 = add i32 %i, 1
  %cmp = icmp slt i32 %i1, %n
  br i1 %cmp, label %loop, label %exit
exit:
  %R = phi double [ %B, %loop ]
  ret double %R
}
)"));
  const CachingInfo &CI = caching();
  ASSERT_TRUE(CI.dependence().isControlled(block("loop")));
  EXPECT_EQ(CI.classify(inst("A")), CacheClass::Cache);
  EXPECT_TRUE(CI.isSpeculated(inst("A")));
  EXPECT_EQ(CI.storeBlock(inst("A")), block("entry"));
  EXPECT_FALSE(CI.isRematerialized(inst("A")));
  EXPECT_FALSE(verifyFunction(*F, &errs()));
}

TEST_F(CachingAnalysisTest, ValueOnlyTheLoaderNeedsIsStatic) {
  ASSERT_TRUE(parse(R"(
define double @test(double "shaderjit.dependent" %p, double "shaderjit.pixel" %x, double %u) {
entry:
  %A = fmul double %x, %u
  %B = fadd double %A, %x
  %C = fmul double %B, %p
  %U = fmul double %u, 3.0
  %D = fadd double %C, %U
  ret double %D
}
)"));
  const CachingInfo &CI = caching();
  EXPECT_EQ(CI.classify(inst("A")), CacheClass::Static);
  EXPECT_FALSE(CI.isReaderLive(inst("A")));
  EXPECT_EQ(CI.classify(inst("B")), CacheClass::Cache);
  EXPECT_EQ(CI.classify(inst("U")), CacheClass::Uniform);
  EXPECT_FALSE(verifyFunction(*F, &errs()));
}

/// The line of Out that prints the instruction starting with Text.
std::string lineOf(const std::string &Out, StringRef Text) {
  SmallVector<StringRef, 32> Lines;
  StringRef(Out).split(Lines, '\n');
  for (StringRef L : Lines)
    if (L.contains(Text))
      return L.str();
  return "";
}

TEST_F(CachingAnalysisTest, PrinterPassShowsClassesAndReasons) {
  ASSERT_TRUE(parse(R"(
define double @test(double "shaderjit.dependent" %p, i32 "shaderjit.pixel" %i, double %u) {
entry:
  %xi = sitofp i32 %i to double
  %c = fcmp ogt double %p, 0.0
  %U = fmul double %u, %u
  br i1 %c, label %then, label %join
then:
  %S = fmul double %u, %xi
  %B = fmul double %S, %S
  %D = fmul double %B, %p
  %A = fmul double %D, %xi
  br label %join
join:
  %C = phi double [ %A, %then ], [ %U, %entry ]
  ret double %C
}
)"));
  FunctionPassManager FPM;
  EXPECT_FALSE(
      bool(AM->PB.parsePassPipeline(FPM, "print<shaderjit-caching>")));
  testing::internal::CaptureStdout();
  FPM.run(*F, fam());
  outs().flush();
  std::string Piped = testing::internal::GetCapturedStdout();
  EXPECT_NE(Piped.find("Caching for function 'test':"), std::string::npos)
      << Piped;

  std::string Out;
  raw_string_ostream OS(Out);
  CachingAnalysisPrinterPass(OS).run(*F, fam());
  OS.flush();
  EXPECT_NE(Out.find("Caching for function 'test':"), std::string::npos)
      << Out;
  std::string B = lineOf(Out, "%B = fmul");
  EXPECT_TRUE(StringRef(B).starts_with("  cache ")) << B;
  EXPECT_NE(B.find("; speculated into %entry"), std::string::npos) << B;
  std::string Xi = lineOf(Out, "%xi = sitofp");
  EXPECT_TRUE(StringRef(Xi).starts_with("  dynamic R ")) << Xi;
  EXPECT_NE(Xi.find("; recomputed: a cast of an input"), std::string::npos)
      << Xi;
  EXPECT_TRUE(StringRef(lineOf(Out, "%D = fmul")).starts_with("  dynamic R "))
      << Out;
  EXPECT_TRUE(StringRef(lineOf(Out, "%U = fmul")).starts_with("  uniform R "))
      << Out;
  std::string S = lineOf(Out, "%S = fmul");
  EXPECT_TRUE(StringRef(S).starts_with("  static ")) << S;
  EXPECT_EQ(S.find(" R "), std::string::npos) << S;
  EXPECT_FALSE(verifyFunction(*F, &errs()));
}

} // namespace
