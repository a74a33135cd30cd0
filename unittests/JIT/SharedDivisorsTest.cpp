//===- SharedDivisorsTest.cpp - Refined quotients are the divisions' bits -===//
///
/// \file
/// The JIT's shared-divisor refinement (JIT/SharedDivisors.h) against the
/// CPU's division, bit for bit, in a JIT-compiled vector loop of three
/// divisions by one divisor: numerators and divisors over the whole
/// exponent range (both sides of the refinement's range), quotients next to
/// a rounding midpoint, divisors whose significand is all ones, and the
/// special values, so that vectors take both the refinement and the
/// fallback.
///
//===----------------------------------------------------------------------===//

#include "JIT/SharedDivisors.h"
#include "JIT/JIT.h"

#include "llvm/ADT/bit.h"
#include "llvm/AsmParser/Parser.h"
#include "llvm/IR/InstIterator.h"
#include "llvm/IR/Instructions.h"
#include "llvm/IR/LLVMContext.h"
#include "llvm/IR/Module.h"
#include "llvm/Support/SourceMgr.h"

#include "gtest/gtest.h"

#include <cmath>
#include <limits>
#include <random>

using namespace llvm;
using namespace shaderjit;

namespace {

/// `void @div3(ptr A, ptr B, ptr C, ptr D, ptr Out, i64 N)`: for each of N
/// vectors of Width doubles, Out gets A / D, B / D and C / D.
std::string loopIR(unsigned Width) {
  std::string V = "<" + std::to_string(Width) + " x double>";
  std::string IR = R"(
define void @div3(ptr %a, ptr %b, ptr %c, ptr %d, ptr %out, i64 %n) {
entry:
  br label %loop
loop:
  %i = phi i64 [ 0, %entry ], [ %i.next, %loop ]
  %pa = getelementptr VEC, ptr %a, i64 %i
  %pb = getelementptr VEC, ptr %b, i64 %i
  %pc = getelementptr VEC, ptr %c, i64 %i
  %pd = getelementptr VEC, ptr %d, i64 %i
  %va = load VEC, ptr %pa, align 8
  %vb = load VEC, ptr %pb, align 8
  %vc = load VEC, ptr %pc, align 8
  %vd = load VEC, ptr %pd, align 8
  %qa = fdiv VEC %va, %vd
  %qb = fdiv VEC %vb, %vd
  %qc = fdiv VEC %vc, %vd
  %oa = getelementptr [3 x VEC], ptr %out, i64 %i, i64 0
  %ob = getelementptr [3 x VEC], ptr %out, i64 %i, i64 1
  %oc = getelementptr [3 x VEC], ptr %out, i64 %i, i64 2
  store VEC %qa, ptr %oa, align 8
  store VEC %qb, ptr %ob, align 8
  store VEC %qc, ptr %oc, align 8
  %i.next = add i64 %i, 1
  %done = icmp eq i64 %i.next, %n
  br i1 %done, label %exit, label %loop
exit:
  ret void
}
)";
  for (size_t P; (P = IR.find("VEC")) != std::string::npos;)
    IR.replace(P, 3, V);
  return IR;
}

std::unique_ptr<Module> parse(const std::string &IR, LLVMContext &Ctx) {
  SMDiagnostic Err;
  std::unique_ptr<Module> M = parseAssemblyString(IR, Err, Ctx);
  EXPECT_TRUE(M) << Err.getMessage().str();
  return M;
}

/// A double with a random significand and sign and an exponent in
/// [MinExp, MaxExp].
double randomDouble(std::mt19937_64 &Rng, int MinExp, int MaxExp) {
  uint64_t Exp = uint64_t(1023 + MinExp + int(Rng() % (MaxExp - MinExp + 1)));
  return bit_cast<double>((Rng() & 0x800fffffffffffffULL) | (Exp << 52));
}

/// Numerators and divisors: one of several kinds per lane, so that some
/// vectors are in the refinement's range in every lane and others not.
struct Operands {
  std::vector<double> A, B, C, D;
};

Operands operands(size_t N, unsigned Width) {
  std::mt19937_64 Rng(20261216);
  const double Specials[] = {0.0,
                             -0.0,
                             1.0,
                             -1.0,
                             std::numeric_limits<double>::infinity(),
                             -std::numeric_limits<double>::infinity(),
                             std::numeric_limits<double>::quiet_NaN(),
                             std::numeric_limits<double>::denorm_min(),
                             -std::numeric_limits<double>::min(),
                             std::numeric_limits<double>::max(),
                             0x1p-250,
                             0x1p250,
                             0x1p-240,
                             0x1p240,
                             0x1.fffffffffffffp-241,
                             0x1.0000000000001p240};
  Operands O;
  for (size_t V = 0; V < N; V += Width) {
    // Most vectors: moderate values, as in shading; a quarter of them wide.
    int Kind = int(Rng() % 8);
    for (size_t L = V; L < V + Width; ++L) {
      double D = randomDouble(Rng, -8, 8);
      if (Kind == 1)
        D = bit_cast<double>(bit_cast<uint64_t>(D) |
                             0x000fffffffffffffULL); // all ones
      if (Kind == 2)
        D = randomDouble(Rng, -300, 300);
      double Q[3];
      for (double &X : Q) {
        X = randomDouble(Rng, -8, 8);
        if (Kind == 2)
          X = randomDouble(Rng, -300, 300);
        if (Kind == 3) {
          // A quotient next to the midpoint of X and its successor.
          double Mid = X + (std::nextafter(X, 2 * X) - X) / 2;
          X = Mid * D;
          if (Rng() % 2)
            X = std::nextafter(X, Rng() % 2 ? 0.0 : 2 * X);
        } else {
          X *= D;
        }
        if (Kind == 4 && Rng() % 4 == 0)
          X = Specials[Rng() % std::size(Specials)];
      }
      if (Kind == 5 && Rng() % 4 == 0)
        D = Specials[Rng() % std::size(Specials)];
      if (Kind == 6 && Rng() % 2 == 0)
        Q[Rng() % 3] = Rng() % 2 ? 0.0 : -0.0;
      O.A.push_back(Q[0]);
      O.B.push_back(Q[1]);
      O.C.push_back(Q[2]);
      O.D.push_back(D);
    }
  }
  return O;
}

class SharedDivisorsTest : public ::testing::TestWithParam<unsigned> {};

TEST_P(SharedDivisorsTest, RefinedQuotientsAreTheDivisionsBits) {
  unsigned Width = GetParam();
  auto E = JITEngine::get();
  ASSERT_TRUE(bool(E)) << toString(E.takeError());

  // Where the host has FMA, the loop's three divisions are refined (the
  // loop is short: the JIT's pipeline would leave it alone).
  auto Ctx = std::make_unique<LLVMContext>();
  std::unique_ptr<Module> M = parse(loopIR(Width), *Ctx);
  ASSERT_TRUE(M);
  E->configureModule(*M);
  Function &F = *M->getFunction("div3");
  bool HostFMA =
      F.getFnAttribute("target-features").getValueAsString().contains("+fma");
  EXPECT_EQ(shareDivisors(F, /*ShortBlocks=*/true), HostFMA);
  unsigned Divisions = 0, Fallback = 0;
  for (Instruction &I : instructions(F)) {
    Divisions += I.getOpcode() == Instruction::FDiv;
    Fallback += I.getOpcode() == Instruction::FDiv &&
                I.getParent()->getName().ends_with(".exact");
  }
  // 1 / d, and the three on the fallback branch.
  EXPECT_EQ(Divisions, HostFMA ? 4u : 3u);
  EXPECT_EQ(Fallback, HostFMA ? 3u : 0u);

  auto CM = E->compile(std::move(M), std::move(Ctx), {"div3"}, MathMode::Exact);
  ASSERT_TRUE(bool(CM)) << toString(CM.takeError());
  using Fn = void (*)(const double *, const double *, const double *,
                      const double *, double *, int64_t);
  auto *Div3 = reinterpret_cast<Fn>((*CM)->symbols()[0]);

  const size_t N = size_t(1) << 20;
  Operands O = operands(N, Width);
  std::vector<double> Out(3 * N);
  Div3(O.A.data(), O.B.data(), O.C.data(), O.D.data(), Out.data(),
       int64_t(N / Width));
  size_t Mismatches = 0;
  for (size_t K = 0; K < N; ++K) {
    size_t V = K / Width, L = K % Width;
    const double *Num[3] = {&O.A[K], &O.B[K], &O.C[K]};
    for (int J = 0; J < 3; ++J) {
      double Want = *Num[J] / O.D[K];
      double Got = Out[(3 * V + J) * Width + L];
      if (bit_cast<uint64_t>(Got) != bit_cast<uint64_t>(Want) &&
          ++Mismatches <= 5)
        ADD_FAILURE() << std::hexfloat << *Num[J] << " / " << O.D[K] << ": got "
                      << Got << ", want " << Want;
    }
  }
  EXPECT_EQ(Mismatches, 0u);
}

INSTANTIATE_TEST_SUITE_P(Widths, SharedDivisorsTest, ::testing::Values(4, 8),
                         [](const auto &Info) {
                           return std::to_string(Info.param) + "Lanes";
                         });

} // namespace
