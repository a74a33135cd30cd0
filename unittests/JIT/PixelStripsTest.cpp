//===- PixelStripsTest.cpp - Strips around uniform loops, on real kernels -===//
///
/// lib/JIT/PixelStrips.cpp on shaders rather than on hand-written IR (the
/// lit test): Texture's kernels and a shader with every shape the rewrite
/// handles walk strips and vectorize inside them, and every kernel gives
/// the same bits with and without strips, and at 256- and 512-bit vectors
/// (KernelConfig::VectorBits), and interleaved or not
/// (KernelConfig::Interleave), on spans of every length around the strip
/// width and the vector widths.
///
//===----------------------------------------------------------------------===//

#include "JIT/PixelStrips.h"
#include "Frontend/Frontend.h"
#include "JIT/JIT.h"
#include "Support/ShadeABI.h"
#include "shaderjit/Engine.h"
#include "shaderjit/Scene.h"
#include "shaderjit/Shader.h"

#include "llvm/ADT/DenseMap.h"
#include "llvm/Analysis/LoopInfo.h"
#include "llvm/IR/InstIterator.h"
#include "llvm/IR/IntrinsicInst.h"
#include "llvm/IR/LLVMContext.h"
#include "llvm/IR/Module.h"

#include "gtest/gtest.h"

#include <algorithm>
#include <cstring>

using namespace llvm;
using namespace shaderjit;

namespace {

/// A uniform loop over an int parameter around noise and pow, a loop nested
/// in it, a per-pixel branch and an early return after them, a condition
/// whose first operand is uniform (`u || v`), a per-pixel flag carried
/// through the loop, and chains of equality tests (which LLVM turns into
/// switches) on a uniform and on a per-pixel value.
const char *ShapesSource = R"(
#pragma shaderjit param n default(3) range(0, 6)
#pragma shaderjit param a default(0.5) range(0, 1)
#pragma shaderjit param b default(2) range(1, 4)
void Shapes(int i, int j, Vec eye_position, Vec surface_normal, Flt depth,
            Matrix view_inverse, Matrix model_inverse, Matrix shade_inverse,
            PImageStruct dib, int n, double a, double b) {
  Vec p = trans_vector(view_inverse, vec(i, j, depth));
  double sum = 0.0, w = 1.0;
  int flag = 0;
  for (int k = 0; k < n; k++) {
    sum = sum + w * noise(VecScalarMul(p, w));
    for (int m = 0; m < 2; m++)
      sum = sum + pow(fabs(surface_normal.y) + 0.25, b + m);
    flag = flag ^ (sum > a);
    int r = k % 3;
    if (r == 0)
      w = w * 2.0;
    else if (r == 1)
      w = w * 3.0;
    else
      w = w + 1.0;
  }
  int c = i % 4;
  if (c == 0)
    sum = sum * 0.5;
  else if (c == 2)
    sum = sum + depth;
  else if (c == 3)
    sum = sum - depth;
  if (a > 0.9 || surface_normal.x > 0.5) {
    SetPixelColor(j, i, vec(1.0, sum, 0.0), dib);
    return;
  }
  double g = sum > 0 ? sqrt(sum) : -sum * a;
  SetPixelColor(j, i, vec(g, (double)flag, depth * b), dib);
}
)";

std::shared_ptr<const Shader> shader(const std::string &Name) {
  auto S =
      Name == "shapes"
          ? Shader::compileSource(ShapesSource, "shapes.c")
          : Shader::compileSource(*Shader::shippedSource(Name), Name + ".c");
  EXPECT_TRUE(S) << S.message();
  return S ? *S : nullptr;
}

/// A shader named Name with the standard inputs and one control parameter
/// `double a` in [0, 1], whose body is Body.
Result<std::shared_ptr<const Shader>> shaderWithA(const std::string &Name,
                                                  const std::string &Body) {
  std::string Src = "#pragma shaderjit param a default(0.5) range(0, 1)\n"
                    "void " +
                    Name;
  Src += R"((int i, int j, Vec eye_position, Vec surface_normal, Flt depth,
    Matrix view_inverse, Matrix model_inverse, Matrix shade_inverse,
    PImageStruct dib, double a) {
)";
  return Shader::compileSource(Src + Body + "}\n", Name + ".c");
}

/// S's module with its original kernel `k` built with Opts, before
/// optimization; null (and a test failure) if S does not load.
std::unique_ptr<Module>
originalKernel(const Shader &S, const KernelOptions &Opts, LLVMContext &Ctx) {
  auto M = loadShaderModule(S, Ctx);
  EXPECT_TRUE(bool(M));
  if (!M) {
    consumeError(M.takeError());
    return nullptr;
  }
  buildKernel(**M, *(*M)->getFunction(shadeabi::ShadeFunction), "k",
              KernelKind::Original, 0, Opts);
  return std::move(*M);
}

/// Builds and optimizes the original kernel with Opts; LaneLoops counts the
/// lane loops before optimization, Widest (if given) the most doubles in
/// one vector after it, Calls (if given) the intrinsic calls after it by
/// intrinsic, and the result is the number of loops the loop vectorizer
/// vectorized.
unsigned vectorizedLoops(const Shader &S, const KernelOptions &Opts,
                         unsigned &LaneLoops, unsigned *Widest = nullptr,
                         DenseMap<Intrinsic::ID, unsigned> *Calls = nullptr) {
  LLVMContext Ctx;
  std::unique_ptr<Module> M = originalKernel(S, Opts, Ctx);
  if (!M)
    return 0;
  LaneLoops = 0;
  for (BasicBlock &BB : *M->getFunction("k.loop"))
    LaneLoops += BB.getName().ends_with(".lanes");
  auto E = JITEngine::get();
  EXPECT_TRUE(bool(E));
  if (!E)
    return 0;
  E->optimize(*M, MathMode::Exact);
  unsigned N = 0;
  for (Instruction &I : instructions(*M->getFunction("k"))) {
    if (auto *Call = dyn_cast<IntrinsicInst>(&I); Calls && Call)
      ++(*Calls)[Call->getIntrinsicID()];
    if (auto *VT = dyn_cast<FixedVectorType>(I.getType()))
      if (Widest && VT->getElementType()->isDoubleTy())
        *Widest = std::max(*Widest, unsigned(VT->getNumElements()));
    if (MDNode *Loop = I.getMetadata(LLVMContext::MD_loop))
      for (const MDOperand &Op : Loop->operands())
        if (auto *Prop = dyn_cast_or_null<MDNode>(Op.get()))
          if (auto *Name = dyn_cast<MDString>(Prop->getOperand(0)))
            N += Name->getString() == "llvm.loop.isvectorized";
  }
  return N;
}

/// The interleave count that each loop of S's original kernel marked for
/// the vectorizer (the pixel loop, or the strip loop and the lane loops)
/// asks for, 1 where it leaves LLVM's choice, in block order, before
/// optimization.
std::vector<unsigned> interleaveCounts(const Shader &S,
                                       const KernelOptions &Opts) {
  LLVMContext Ctx;
  std::unique_ptr<Module> M = originalKernel(S, Opts, Ctx);
  if (!M)
    return {};
  std::vector<unsigned> Counts;
  for (BasicBlock &BB : *M->getFunction("k.loop")) {
    MDNode *ID = BB.getTerminator()->getMetadata(LLVMContext::MD_loop);
    if (!ID ||
        !findOptionMDForLoopID(ID, "llvm.loop.vectorize.predicate.enable"))
      continue;
    unsigned N = 1;
    if (MDNode *C = findOptionMDForLoopID(ID, "llvm.loop.interleave.count"))
      N = mdconst::extract<ConstantInt>(C->getOperand(1))->getZExtValue();
    Counts.push_back(N);
  }
  return Counts;
}

KernelOptions withStrips(bool Strips) {
  KernelOptions Opts;
  Opts.Strips = Strips;
  return Opts;
}

TEST(PixelStripsTest, KernelsWithUniformLoopsVectorizeInStrips) {
  for (const char *Name : {"texture", "shapes"}) {
    auto S = shader(Name);
    ASSERT_TRUE(S);
    unsigned With = 0, Without = 0;
    // Without strips the pixel loop is not innermost and stays scalar.
    EXPECT_GE(vectorizedLoops(*S, withStrips(true), With), 3u) << Name;
    EXPECT_EQ(vectorizedLoops(*S, withStrips(false), Without), 0u) << Name;
    EXPECT_GE(With, 3u) << Name;
    EXPECT_EQ(Without, 0u) << Name;
  }
}

/// The kernel builder's counts by kind, loop and arithmetic per pixel.
TEST(PixelStripsTest, InterleaveCountsFollowTheKernelsCompileBudget) {
  const unsigned Heavy = HeavyLoopArithmetic,
                 Long = ReaderFourIterationsArithmetic + 1;
  for (KernelKind K :
       {KernelKind::Original, KernelKind::Loader, KernelKind::Reader})
    for (bool Lane : {false, true})
      EXPECT_EQ(chooseInterleave(K, Lane, Heavy - 1), 1u);
  EXPECT_EQ(chooseInterleave(KernelKind::Original, false, Heavy), 4u);
  EXPECT_EQ(chooseInterleave(KernelKind::Original, false, Long), 4u);
  EXPECT_EQ(chooseInterleave(KernelKind::Reader, false, Heavy), 4u);
  EXPECT_EQ(chooseInterleave(KernelKind::Reader, false, Long - 1), 4u);
  EXPECT_EQ(chooseInterleave(KernelKind::Reader, false, Long), 2u);
  EXPECT_EQ(chooseInterleave(KernelKind::Loader, false, Long), 2u);
  EXPECT_EQ(chooseInterleave(KernelKind::Original, true, Long), 2u);
  EXPECT_EQ(chooseInterleave(KernelKind::Reader, true, Long), 2u);
  EXPECT_EQ(chooseInterleave(KernelKind::Loader, true, Long), 1u);
}

/// Phong's pixel work (pow inlined) is a long chain of arithmetic: the
/// original's pixel loop interleaves four vector iterations, which shows
/// after optimization as four masked stores per colour channel. Texture's
/// lane loops with the noise routine interleave two; a shader with little
/// arithmetic, and Texture's other lane loops, keep LLVM's choice unless a
/// count is asked for.
TEST(PixelStripsTest, LoopsWithLongArithmeticInterleave) {
  auto Phong = shader("phong"), Texture = shader("texture");
  auto Light = shaderWithA(
      "Light",
      "  SetPixelColor(j, i, vec(a * depth, a, surface_normal.x), dib);\n");
  ASSERT_TRUE(Phong && Texture && Light) << Light.message();
  KernelOptions Default, LLVMChoice, Three;
  LLVMChoice.Interleave = 1;
  Three.Interleave = 3;
  EXPECT_EQ(interleaveCounts(*Phong, Default), std::vector<unsigned>{4});
  EXPECT_EQ(interleaveCounts(*Phong, LLVMChoice), std::vector<unsigned>{1});
  EXPECT_EQ(interleaveCounts(**Light, Default), std::vector<unsigned>{1});
  EXPECT_EQ(interleaveCounts(**Light, Three), std::vector<unsigned>{3});

  // Texture: the strip loop is not innermost; its lane loops take two
  // where they compute noise, LLVM's choice in the others, and a count
  // asked for in all.
  std::vector<unsigned> Lanes = interleaveCounts(*Texture, Default),
                        Asked = interleaveCounts(*Texture, Three);
  ASSERT_GE(Lanes.size(), 4u);
  long Heavy = std::count(Lanes.begin(), Lanes.end(), 2u);
  EXPECT_GE(Heavy, 1);
  EXPECT_GE(std::count(Lanes.begin(), Lanes.end(), 1u), 1);
  EXPECT_EQ(Heavy + std::count(Lanes.begin(), Lanes.end(), 1u),
            long(Lanes.size()));
  EXPECT_EQ(std::count(Asked.begin(), Asked.end(), 3u), long(Asked.size()) - 1);

  unsigned LaneLoops = 0;
  DenseMap<Intrinsic::ID, unsigned> Four, One;
  EXPECT_EQ(vectorizedLoops(*Phong, Default, LaneLoops, nullptr, &Four), 1u);
  EXPECT_EQ(vectorizedLoops(*Phong, LLVMChoice, LaneLoops, nullptr, &One), 1u);
  EXPECT_EQ(One[Intrinsic::masked_store], 3u);
  EXPECT_EQ(Four[Intrinsic::masked_store], 12u);
}

/// The dialect's saturating double-to-int conversions (noise's lattice
/// wrap, a shader's own casts) reach the backend as compares, selects and a
/// plain conversion, which vectorize: llvm.fptosi.sat has no x86 vector
/// form before AVX10.2 and would be converted one lane at a time.
TEST(PixelStripsTest, SaturatingConversionsStayVectorInstructions) {
  auto S = shaderWithA(
      "Cast", "  int k = (int)(depth * a * 1e10);\n"
              "  SetPixelColor(j, i, vec(k % 7, noise(vec(i * a, j, depth)), "
              "0.0), dib);\n");
  ASSERT_TRUE(S) << S.message();
  unsigned LaneLoops = 0;
  DenseMap<Intrinsic::ID, unsigned> Calls;
  EXPECT_EQ(vectorizedLoops(**S, KernelOptions(), LaneLoops, nullptr, &Calls),
            1u);
  EXPECT_EQ(Calls.lookup(Intrinsic::fptosi_sat), 0u);
  EXPECT_GT(Calls.lookup(Intrinsic::masked_gather), 0u)
      << "noise's permutation table is read with gathers";
}

TEST(PixelStripsTest, LoopsThatVaryPerPixelKeepThePixelLoop) {
  auto S = shaderWithA("Varying", R"(
  double x = 0.0;
  int k = 0;
  while (x < depth * a && k < 100) {
    x = x + 0.125;
    k = k + 1;
  }
  SetPixelColor(j, i, vec(x, a, 0.0), dib);
)");
  ASSERT_TRUE(S) << S.message();
  unsigned LaneLoops = 0;
  vectorizedLoops(**S, withStrips(true), LaneLoops);
  EXPECT_EQ(LaneLoops, 0u);
}

/// The first N pixels of Span.
PixelSpan prefix(const PixelSpan &Span, size_t N) {
  PixelSpan P;
  auto Take = [&](auto &To, const auto &From) {
    To.assign(From.begin(), From.begin() + std::min(N, From.size()));
  };
  Take(P.I, Span.I);
  Take(P.J, Span.J);
  Take(P.PixelIndex, Span.PixelIndex);
  for (Plane<float> PixelSpan::*Member :
       {&PixelSpan::Depth, &PixelSpan::NormalX, &PixelSpan::NormalY,
        &PixelSpan::NormalZ, &PixelSpan::S, &PixelSpan::T, &PixelSpan::DsDx,
        &PixelSpan::DsDy, &PixelSpan::DtDx, &PixelSpan::DtDy})
    Take(P.*Member, Span.*Member);
  return P;
}

::testing::AssertionResult sameBits(const ColourPlanes &A,
                                    const ColourPlanes &B) {
  if (A.R.size() != B.R.size())
    return ::testing::AssertionFailure() << "sizes differ";
  for (size_t I = 0; I < A.R.size(); ++I)
    if (std::memcmp(&A.R[I], &B.R[I], 8) || std::memcmp(&A.G[I], &B.G[I], 8) ||
        std::memcmp(&A.B[I], &B.B[I], 8))
      return ::testing::AssertionFailure()
             << "pixel " << I << ": (" << A.R[I] << ", " << A.G[I] << ", "
             << A.B[I] << ") against (" << B.R[I] << ", " << B.G[I] << ", "
             << B.B[I] << ")";
  return ::testing::AssertionSuccess();
}

/// Originals, loaders and readers compiled with ConfigA and with ConfigB give
/// the same bits on the floor's first N pixels, for N around the strip and
/// vector widths and the whole floor.
void expectSameBits(KernelConfig ConfigA, KernelConfig ConfigB) {
  auto G = renderGBuffer(defaultScene(), 160, 120);
  ASSERT_TRUE(G) << G.message();
  size_t FloorIdx = 0;
  while (FloorIdx + 1 < G->Objects.size() &&
         G->Objects[FloorIdx].Name != "floor")
    ++FloorIdx;
  PixelSpan Floor = gatherPixels(*G, uint32_t(FloorIdx + 1));
  const ObjectGeometry &Geometry = G->Objects[FloorIdx];
  ASSERT_GT(Floor.size(), 300u);
  ConfigA.DoubleOutput = ConfigB.DoubleOutput = true;
  struct Case {
    const char *Shader;
    std::vector<std::string> Set;
  } Cases[] = {{"texture", {"flt_terms"}},
               {"texture", {"red0"}},
               {"texture", {"amplitude", "scale_x"}},
               {"shapes", {"b"}},
               {"shapes", {"n"}},
               {"shapes", {"a"}},
               {"phong", {"lx"}},
               {"phong", {"specular"}}};
  for (const Case &C : Cases) {
    auto S = shader(C.Shader);
    ASSERT_TRUE(S);
    std::vector<double> Loaded, Moved;
    for (const ParamInfo &P : S->params()) {
      Loaded.push_back(P.Default);
      bool InSet = std::find(C.Set.begin(), C.Set.end(), P.Name) != C.Set.end();
      Moved.push_back(InSet ? P.at(0.8) : P.Default);
    }
    std::vector<double> U0 = makeUniforms(Geometry, Loaded),
                        U1 = makeUniforms(Geometry, Moved);
    auto OrigA = compileOriginal(*S, ConfigA),
         OrigB = compileOriginal(*S, ConfigB);
    SpecializeOptions SA, SB;
    SA.Kernel = ConfigA;
    SB.Kernel = ConfigB;
    auto SpA = specialize(*S, C.Set, SA), SpB = specialize(*S, C.Set, SB);
    ASSERT_TRUE(OrigA && OrigB && SpA && SpB);
    for (size_t N : {size_t(1), size_t(7), size_t(63), size_t(64), size_t(65),
                     size_t(200), Floor.size()}) {
      SCOPED_TRACE(std::string(C.Shader) + " on " + C.Set[0] + ", " +
                   std::to_string(N) + " pixels");
      PixelSpan Span = prefix(Floor, N);
      ColourPlanes A, B;
      ASSERT_TRUE((*OrigA)->run(Span, U1, A));
      ASSERT_TRUE((*OrigB)->run(Span, U1, B));
      EXPECT_TRUE(sameBits(A, B)) << "original";
      CacheBuffer CA = (*SpA)->allocateCache(N), CB = (*SpB)->allocateCache(N);
      ASSERT_TRUE((*SpA)->runLoader(Span, U0, CA, A));
      ASSERT_TRUE((*SpB)->runLoader(Span, U0, CB, B));
      EXPECT_TRUE(sameBits(A, B)) << "loader";
      ASSERT_TRUE((*SpA)->runReader(Span, U1, CA, A));
      ASSERT_TRUE((*SpB)->runReader(Span, U1, CB, B));
      EXPECT_TRUE(sameBits(A, B)) << "reader";
    }
  }
}

TEST(PixelStripsTest, SameBitsWithAndWithoutStripsOnEverySpanLength) {
  KernelConfig Without;
  Without.Strips = false;
  expectSameBits(KernelConfig(), Without);
}

/// The widest vectors the host has (0), and 256 bits; the same bits at
/// both, and the loops vectorize at the width asked for.
TEST(PixelStripsTest, SameBitsAtEveryVectorWidth) {
  KernelConfig Narrow;
  Narrow.VectorBits = 256;
  expectSameBits(KernelConfig(), Narrow);
}

/// Interleaved as the kernel builder chooses, as LLVM chooses, and three
/// iterations in every loop (lane loops and loaders included): the same
/// bits.
TEST(PixelStripsTest, SameBitsWhateverTheInterleaving) {
  KernelConfig LLVMChoice, Three;
  LLVMChoice.Interleave = 1;
  Three.Interleave = 3;
  expectSameBits(KernelConfig(), LLVMChoice);
  expectSameBits(LLVMChoice, Three);
}

TEST(PixelStripsTest, KernelsVectorizeAtTheWidthAskedFor) {
  auto E = JITEngine::get();
  ASSERT_TRUE(bool(E));
  if ((*E).widestVectorBits() < 512)
    GTEST_SKIP() << "the host has no 512-bit vectors";
  auto S = shader("phong");
  ASSERT_TRUE(S);
  for (unsigned Bits : {256u, 512u}) {
    KernelOptions Opts;
    Opts.VectorBits = Bits;
    unsigned LaneLoops = 0;
    unsigned Widest = 0;
    EXPECT_EQ(vectorizedLoops(*S, Opts, LaneLoops, &Widest), 1u);
    EXPECT_EQ(Widest, Bits / 64) << Bits << "-bit vectors";
  }
}

} // namespace
