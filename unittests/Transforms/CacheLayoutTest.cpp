//===- CacheLayoutTest.cpp - Rules of CacheLayout.cpp ---------------------===//
///
/// \file
/// The three steps of lib/Transforms/CacheLayout.cpp: element sizes (a
/// boolean takes one byte), interference (values stored on one path never
/// share a plane; values on exclusive paths may), and largest-first
/// placement.
///
//===----------------------------------------------------------------------===//

#include "Transforms/CacheLayout.h"
#include "Analysis/CachingAnalysis.h"
#include "PassTestUtil.h"

#include "llvm/IR/DerivedTypes.h"

using namespace llvm;
using namespace shaderjit;
using namespace shaderjit::unittest;

namespace {

class CacheLayoutTest : public PassTest {
protected:
  CacheLayout layout() { return computeCacheLayout(caching()); }
};

TEST_F(CacheLayoutTest, ExclusiveArmsShareOnePlane) {
  ASSERT_TRUE(parse(R"(
define double @test(double "shaderjit.dependent" %p, double "shaderjit.pixel" %x, double "shaderjit.pixel" %y) {
entry:
  %c = fcmp ogt double %x, %y
  br i1 %c, label %left, label %right
left:
  %A = fmul double %x, %y
  %A2 = fmul double %A, %p
  br label %join
right:
  %B = fadd double %x, %y
  %B2 = fdiv double %B, %p
  br label %join
join:
  %C = phi double [ %A2, %left ], [ %B2, %right ]
  ret double %C
}
)"));
  ASSERT_EQ(classOf("A"), CacheClass::Cache);
  ASSERT_EQ(classOf("B"), CacheClass::Cache);
  ASSERT_EQ(classOf("c"), CacheClass::Cache);
  CacheLayout L = layout();
  ASSERT_EQ(L.Planes.size(), 2u);
  EXPECT_EQ(L.PlaneOf.lookup(inst("A")), L.PlaneOf.lookup(inst("B")));
  EXPECT_NE(L.PlaneOf.lookup(inst("A")), L.PlaneOf.lookup(inst("c")));
  EXPECT_EQ(L.Planes[L.PlaneOf.lookup(inst("A"))].ElemBytes, 8u);
  EXPECT_EQ(L.Planes[L.PlaneOf.lookup(inst("A"))].Values.size(), 2u);
  EXPECT_EQ(L.bytesPerPixel(), 9u);
}

TEST_F(CacheLayoutTest, ValuesOnOnePathDoNotShare) {
  // %A and %B in one block, %C in a block after it: all on one path.
  ASSERT_TRUE(parse(R"(
define double @test(double "shaderjit.dependent" %p, double "shaderjit.pixel" %x, double "shaderjit.pixel" %y) {
entry:
  %A = fmul double %x, %y
  %B = fadd double %x, %y
  %c = fcmp ogt double %x, 0.0
  br i1 %c, label %then, label %join
then:
  %C = fsub double %x, %y
  %C2 = fmul double %C, %p
  br label %join
join:
  %D = phi double [ %C2, %then ], [ 0.0, %entry ]
  %s = fmul double %A, %p
  %t = fmul double %B, %s
  %r = fadd double %t, %D
  ret double %r
}
)"));
  CacheLayout L = layout();
  ASSERT_EQ(L.PlaneOf.size(), 4u);
  unsigned PA = L.PlaneOf.lookup(inst("A")), PB = L.PlaneOf.lookup(inst("B")),
           PC = L.PlaneOf.lookup(inst("C"));
  EXPECT_NE(PA, PB);
  EXPECT_NE(PA, PC);
  EXPECT_NE(PB, PC);
  EXPECT_EQ(L.bytesPerPixel(), 3u * 8u + 1u);
}

TEST_F(CacheLayoutTest, BooleanTakesOneByte) {
  ASSERT_TRUE(parse(testIR("Analysis/Caching/cached-branch-condition.ll")));
  CacheLayout L = layout();
  ASSERT_EQ(L.Planes.size(), 1u);
  EXPECT_EQ(L.Planes[0].ElemBytes, 1u);
  EXPECT_EQ(L.bytesPerPixel(), 1u);
  EXPECT_EQ(L.Planes[0].Values[0], inst("A"));
  EXPECT_TRUE(cacheStorageType(inst("A")->getType())->isIntegerTy(8));
  Type *D = Type::getDoubleTy(*Ctx);
  EXPECT_EQ(cacheStorageType(D), D);
}

TEST_F(CacheLayoutTest, DifferentSizesNeverShare) {
  // An i32 and a double on exclusive paths still take separate planes,
  // placed largest first.
  ASSERT_TRUE(parse(R"(
define double @test(double "shaderjit.dependent" %p, i32 "shaderjit.pixel" %i, double "shaderjit.pixel" %x) {
entry:
  %c = fcmp ogt double %x, 0.0
  br i1 %c, label %left, label %right
left:
  %A = mul i32 %i, %i
  %pi = fptosi double %p to i32
  %A2 = add i32 %A, %pi
  %A3 = sitofp i32 %A2 to double
  br label %join
right:
  %B = fmul double %x, %x
  %B2 = fmul double %B, %p
  br label %join
join:
  %C = phi double [ %A3, %left ], [ %B2, %right ]
  ret double %C
}
)"));
  CacheLayout L = layout();
  ASSERT_EQ(L.Planes.size(), 3u);
  EXPECT_EQ(L.Planes[0].ElemBytes, 8u);
  EXPECT_EQ(L.Planes[1].ElemBytes, 4u);
  EXPECT_EQ(L.Planes[2].ElemBytes, 1u);
  EXPECT_EQ(L.PlaneOf.lookup(inst("B")), 0u);
  EXPECT_EQ(L.PlaneOf.lookup(inst("A")), 1u);
  EXPECT_EQ(L.bytesPerPixel(), 13u);
}

TEST_F(CacheLayoutTest, ArmsInsideLoopDoNotShare) {
  // The two arms are exclusive within one iteration, but each reaches the
  // other through the back edge.
  ASSERT_TRUE(parse(R"(
define double @test(double "shaderjit.dependent" %p, double "shaderjit.pixel" %x, double "shaderjit.pixel" %y) {
entry:
  br label %header
header:
  %i = phi i32 [ 0, %entry ], [ %i1, %latch ]
  %acc = phi double [ 0.0, %entry ], [ %acc1, %latch ]
  %c = fcmp ogt double %x, %y
  br i1 %c, label %left, label %right
left:
  %A = fmul double %x, %y
  %A2 = fmul double %A, %p
  br label %latch
right:
  %B = fadd double %x, %y
  %B2 = fmul double %B, %p
  br label %latch
latch:
  %v = phi double [ %A2, %left ], [ %B2, %right ]
  %acc1 = fadd double %acc, %v
  %i1 = add i32 %i, 1
  %e = icmp slt i32 %i1, 3
  br i1 %e, label %header, label %exit
exit:
  %R = phi double [ %acc1, %latch ]
  ret double %R
}
)"));
  ASSERT_EQ(classOf("A"), CacheClass::Cache);
  ASSERT_EQ(classOf("B"), CacheClass::Cache);
  CacheLayout L = layout();
  EXPECT_NE(L.PlaneOf.lookup(inst("A")), L.PlaneOf.lookup(inst("B")));
}

TEST_F(CacheLayoutTest, SpeculatedValuesInterfereAtTheirAnchor) {
  // %A and %B sit on exclusive arms of a dependent branch, but both are
  // speculated into %entry, where the loader stores both.
  ASSERT_TRUE(parse(R"(
define double @test(double "shaderjit.dependent" %p, double "shaderjit.pixel" %x, double "shaderjit.pixel" %y) {
entry:
  %c = fcmp ogt double %p, 0.0
  br i1 %c, label %left, label %right
left:
  %A = fmul double %x, %y
  %A2 = fmul double %A, %p
  br label %join
right:
  %B = fadd double %x, %y
  %B2 = fmul double %B, %p
  br label %join
join:
  %C = phi double [ %A2, %left ], [ %B2, %right ]
  ret double %C
}
)"));
  ASSERT_TRUE(caching().isSpeculated(inst("A")));
  ASSERT_TRUE(caching().isSpeculated(inst("B")));
  CacheLayout L = layout();
  ASSERT_EQ(L.Planes.size(), 2u);
  EXPECT_NE(L.PlaneOf.lookup(inst("A")), L.PlaneOf.lookup(inst("B")));
  EXPECT_EQ(L.bytesPerPixel(), 16u);
}

TEST_F(CacheLayoutTest, NothingCachedGivesEmptyLayout) {
  ASSERT_TRUE(parse(R"(
define double @test(double "shaderjit.dependent" %p, double "shaderjit.pixel" %x, double %u) {
entry:
  %A = fmul double %p, %u
  ret double %A
}
)"));
  CacheLayout L = layout();
  EXPECT_TRUE(L.Planes.empty());
  EXPECT_EQ(L.bytesPerPixel(), 0u);
}

} // namespace
