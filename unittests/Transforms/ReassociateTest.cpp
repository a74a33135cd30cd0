//===- ReassociateTest.cpp - Grouping independent terms -------------------===//
///
/// The rules of lib/Transforms/Reassociate.cpp: a sum mixing a dependent
/// term with two per-pixel independent ones is regrouped so that the cache
/// holds one value; a regrouping that saves no slot is not kept.
///
//===----------------------------------------------------------------------===//

#include "Transforms/Reassociate.h"
#include "PassTestUtil.h"
#include "Transforms/CacheLayout.h"

#include "llvm/IR/Instructions.h"

using namespace llvm;
using namespace shaderjit;
using namespace shaderjit::unittest;

namespace {

class ReassociateTest : public PassTest {
protected:
  unsigned bytes() { return computeCacheLayout(caching()).bytesPerPixel(); }
};

/// Phong's (kd*d + ambient) + ks*s, specialized on Param.
std::string phongSum(const std::string &Param) {
  std::string Args;
  for (const char *A : {"kd", "ambient", "ks"})
    Args += std::string(", double ") +
            (A == Param ? "\"shaderjit.dependent\" " : "") + "%" + A;
  return R"(
define double @test(double "shaderjit.pixel" %d, double "shaderjit.pixel" %s)" +
         Args + R"() {
entry:
  %kdd = fmul double %kd, %d
  %kss = fmul double %ks, %s
  %a = fadd double %kdd, %ambient
  %r = fadd double %a, %kss
  ret double %r
}
)";
}

TEST_F(ReassociateTest, IndependentTermsBecomeOneCachedValue) {
  ASSERT_TRUE(parse(phongSum("ambient")));
  EXPECT_EQ(bytes(), 16u);
  ASSERT_TRUE(reassociateForCaching(*F, fam()));
  EXPECT_EQ(bytes(), 8u);
  // (kd*d + ks*s) + ambient.
  auto *Ret = cast<ReturnInst>(F->getEntryBlock().getTerminator());
  auto *Sum = dyn_cast<BinaryOperator>(Ret->getReturnValue());
  ASSERT_TRUE(Sum);
  EXPECT_EQ(Sum->getOperand(1), arg("ambient"));
  auto *Indep = dyn_cast<BinaryOperator>(Sum->getOperand(0));
  ASSERT_TRUE(Indep);
  EXPECT_EQ(Indep->getOperand(0), inst("kdd"));
  EXPECT_EQ(Indep->getOperand(1), inst("kss"));
  ASSERT_EQ(caching().cacheValues().size(), 1u);
  EXPECT_EQ(caching().cacheValues()[0], Indep);
  EXPECT_FALSE(verifyFunction(*F, &errs()));
}

TEST_F(ReassociateTest, NothingSavedNothingChanged) {
  // On kd: kd*d + (ambient + ks*s) would still cache two values.
  ASSERT_TRUE(parse(phongSum("kd")));
  std::string Before;
  raw_string_ostream(Before) << *F;
  EXPECT_FALSE(reassociateForCaching(*F, fam()));
  std::string After;
  raw_string_ostream(After) << *F;
  EXPECT_EQ(Before, After);
  EXPECT_EQ(M->size(), 1u) << "the trial copy is gone";
}

TEST_F(ReassociateTest, AlreadyGroupedTreesKeepTheirOrder) {
  // %r is regrouped (a slot saved), so the rewritten function is kept; %g
  // combines its independent terms in %i already, and rebuilding it would
  // change its rounding for nothing.
  ASSERT_TRUE(parse(R"(
define double @test(double "shaderjit.dependent" %p, double "shaderjit.dependent" %q, double "shaderjit.pixel" %d, double "shaderjit.pixel" %s, double %kd, double %ks) {
entry:
  %kdd = fmul double %kd, %d
  %kss = fmul double %ks, %s
  %a = fadd double %kdd, %p
  %r = fadd double %a, %kss
  %i = fadd double %d, %s
  %j = fadd double %q, %i
  %g = fadd double %p, %j
  %m = fmul double %r, %g
  ret double %m
}
)"));
  EXPECT_EQ(bytes(), 24u);
  ASSERT_TRUE(reassociateForCaching(*F, fam()));
  EXPECT_EQ(bytes(), 16u);
  Instruction *G = inst("g"), *J = inst("j");
  EXPECT_EQ(G->getOperand(0), arg("p"));
  EXPECT_EQ(G->getOperand(1), J);
  EXPECT_EQ(J->getOperand(0), arg("q"));
  EXPECT_EQ(J->getOperand(1), inst("i"));
  EXPECT_FALSE(verifyFunction(*F, &errs()));
}

} // namespace
