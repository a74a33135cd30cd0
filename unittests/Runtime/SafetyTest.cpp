//===- SafetyTest.cpp - Shaders cannot trap, hang or exhaust memory -------===//

#include "RuntimeTestUtil.h"

#include "shaderjit/Timing.h"

#include <climits>
#include <cmath>

using namespace shaderjit;
using namespace shaderjit::testutil;

namespace {

/// Compiles a shader whose body is Body, with control parameters
/// `int a, int b, double x`.
std::shared_ptr<const Shader> shaderWith(const std::string &Body) {
  std::string Src =
      "void S(int i, int j, Vec e, Vec n, Flt d, Matrix v, Matrix m,\n"
      "       Matrix s, PImageStruct dib, int a, int b, double x) {\n" +
      Body + "\n}\n";
  auto S = Shader::compileSource(Src, "safety.c");
  EXPECT_TRUE(S) << S.message();
  return S ? *S : nullptr;
}

/// N pixels in a row (i = 0 .. N-1, j = 0) at depth 0.5, facing up.
PixelSpan rowOfPixels(int N) {
  PixelSpan Span;
  for (int P = 0; P < N; ++P) {
    Span.I.push_back(P);
    Span.J.push_back(0);
    Span.Depth.push_back(0.5f);
    Span.NormalX.push_back(0);
    Span.NormalY.push_back(1);
    Span.NormalZ.push_back(0);
    Span.PixelIndex.push_back(P);
  }
  return Span;
}

/// S's unspecialized kernel writing doubles; null (and a test failure) if
/// it does not compile.
std::shared_ptr<const OriginalKernel> doubleOriginal(const Shader &S) {
  KernelConfig C;
  C.DoubleOutput = true;
  auto K = compileOriginal(S, C);
  EXPECT_TRUE(K) << K.message();
  return K ? *K : nullptr;
}

/// The colour the unspecialized shader gives on one pixel.
std::array<double, 3> shadeOne(const Shader &S, double A, double B, double X) {
  auto K = doubleOriginal(S);
  PixelSpan Span = rowOfPixels(1);
  ColourPlanes Out;
  EXPECT_TRUE(K &&
              K->run(Span, makeUniforms(ObjectGeometry(), {A, B, X}), Out));
  return {Out.R[0], Out.G[0], Out.B[0]};
}

TEST(SafetyTest, IntegerDivisionByZeroIsZero) {
  auto S =
      shaderWith("  SetPixelColor(j, i, vec(a / b, a % b, 7 / (b - b)), dib);");
  auto C = shadeOne(*S, 7, 0, 0);
  EXPECT_EQ(C[0], 0);
  EXPECT_EQ(C[1], 0);
  EXPECT_EQ(C[2], 0);
  C = shadeOne(*S, 7, 2, 0);
  EXPECT_EQ(C[0], 3);
  EXPECT_EQ(C[1], 1);
}

TEST(SafetyTest, IntMinOverMinusOneWraps) {
  auto S = shaderWith(
      "  int q = a - 2147483647 - 1;\n"
      "  SetPixelColor(j, i, vec(q / b, q % b, a + 2147483647), dib);");
  auto C = shadeOne(*S, 0, -1, 0);
  EXPECT_EQ(C[0], double(INT_MIN));
  EXPECT_EQ(C[1], 0);
  C = shadeOne(*S, 1, -1, 0);
  EXPECT_EQ(C[2], double(INT_MIN)) << "signed overflow wraps";
}

TEST(SafetyTest, ConversionsSaturateAndShiftsWrap) {
  auto S = shaderWith(
      "  SetPixelColor(j, i, vec((int)x, (int)(x - x), 1 << b), dib);");
  auto C = shadeOne(*S, 0, 33, 1e300);
  EXPECT_EQ(C[0], double(INT_MAX));
  EXPECT_EQ(C[1], 0) << "NaN converts to 0"; // inf - inf
  EXPECT_EQ(C[2], 2) << "the shift amount is taken modulo 32";
}

/// C's (int) as the dialect defines it: toward zero, saturating, NaN 0.
double saturated(double V) {
  if (std::isnan(V))
    return 0;
  if (V <= double(INT_MIN))
    return INT_MIN;
  if (V >= double(INT_MAX))
    return INT_MAX;
  return std::trunc(V);
}

/// The same conversions on 37 pixels at once, so that they run in the
/// kernel's vector body and its masked tail, around both ends of the int
/// range, at huge values, infinities and NaN.
TEST(SafetyTest, ConversionsSaturateInVectorKernels) {
  auto S = shaderWith("  double y = x + (i - 18) * 0.25;\n"
                      "  SetPixelColor(j, i, vec((int)y, (int)(y * 4.0), "
                      "(int)(-y)), dib);");
  ASSERT_TRUE(S);
  auto K = doubleOriginal(*S);
  ASSERT_TRUE(K);
  PixelSpan Span = rowOfPixels(37);
  for (double X :
       {0.3, -0.3, 2147483647.0, 2147483648.0, -2147483648.0, -2147483649.0,
        536870911.5, 1e300, -1e300, HUGE_VAL, -HUGE_VAL, std::nan("")}) {
    SCOPED_TRACE("x = " + std::to_string(X));
    ColourPlanes Out;
    ASSERT_TRUE(K->run(Span, makeUniforms(ObjectGeometry(), {0, 0, X}), Out));
    for (int P = 0; P < 37; ++P) {
      double V = X + (P - 18) * 0.25;
      EXPECT_EQ(Out.R[P], saturated(V)) << "pixel " << P;
      EXPECT_EQ(Out.G[P], saturated(V * 4.0)) << "pixel " << P;
      EXPECT_EQ(Out.B[P], saturated(-V)) << "pixel " << P;
    }
  }
}

/// fmin and fmax do not depend on their operands' order: -0 is below +0
/// and a NaN loses to a number, in both orders, in a kernel's vector body
/// and its masked tail (37 pixels), on uniform and per-pixel operands.
TEST(SafetyTest, MinAndMaxOfZerosAndNaNsDoNotDependOnTheOrder) {
  const std::string Operands =
      "  double y = x != x ? 1.0 : -x;\n"
      "  double z = (i - 18) * 0.0, w = (18 - i) * 0.0;\n";
  auto Bits = [](double V) { return std::signbit(V) ? "-" : "+"; };
  for (bool Max : {true, false}) {
    std::string F = Max ? "fmax" : "fmin";
    auto S = shaderWith(Operands + "  SetPixelColor(j, i, vec(" + F +
                        "(x, y), " + F + "(y, x), " + F + "(z, w)), dib);");
    ASSERT_TRUE(S);
    auto K = doubleOriginal(*S);
    ASSERT_TRUE(K);
    PixelSpan Span = rowOfPixels(37);
    for (double X : {0.0, -0.0, 2.0, std::nan("")}) {
      SCOPED_TRACE(F + "(x, -x) at x = " + std::to_string(X) + Bits(X));
      ColourPlanes Out;
      ASSERT_TRUE(K->run(Span, makeUniforms(ObjectGeometry(), {0, 0, X}), Out));
      double Y = std::isnan(X) ? 1.0 : -X;
      // The greater or lesser number, zeros ordered by sign.
      double Want = std::isnan(X) ? 1.0
                    : X == 0      ? (Max ? 0.0 : -0.0)
                    : Max         ? std::max(X, Y)
                                  : std::min(X, Y);
      for (int P = 0; P < 37; ++P) {
        EXPECT_EQ(Out.R[P], Want) << "pixel " << P;
        EXPECT_EQ(Out.G[P], Want) << "pixel " << P;
        EXPECT_EQ(std::signbit(Out.R[P]), std::signbit(Want)) << "pixel " << P;
        EXPECT_EQ(std::signbit(Out.G[P]), std::signbit(Want)) << "pixel " << P;
        // z and w are zeros of opposite signs but at pixel 18 (both +0).
        bool Negative = !Max && P != 18;
        EXPECT_EQ(Out.B[P], 0.0) << "pixel " << P;
        EXPECT_EQ(std::signbit(Out.B[P]), Negative)
            << "pixel " << P << ": " << Bits(Out.B[P]) << "0";
      }
    }
  }
}

TEST(SafetyTest, EndlessLoopIsStoppedAndReported) {
  auto S = shaderWith("  double t = 0;\n"
                      "  while (x > 0)\n"
                      "    t = t + noise(vec(t, i, j));\n"
                      "  SetPixelColor(j, i, vec(t, a, b), dib);");
  const SmallScene &Sc = smallScene();
  PixelSpan Span = gatherPixels(Sc.G, 1);
  auto U = makeUniforms(Sc.G.Objects[0], {1, 2, 1.0});
  Stopwatch T0;
  auto K = compileOriginal(*S);
  ASSERT_TRUE(K);
  ColourPlanes Out;
  Status St = (*K)->run(Span, U, Out);
  ASSERT_FALSE(St);
  EXPECT_NE(St.message().find("safety.c: error: a loop ran past the iteration "
                              "budget"),
            std::string::npos)
      << St.message();
  // The loader shades the whole frame, so it runs the loop too.
  auto Sp = specialize(*S, {"a"});
  ASSERT_TRUE(Sp);
  CacheBuffer Cache = (*Sp)->allocateCache(Span.size());
  EXPECT_FALSE((*Sp)->runLoader(Span, U, Cache, Out));
  auto Sx = specialize(*S, {"x"});
  ASSERT_TRUE(Sx);
  Cache = (*Sx)->allocateCache(Span.size());
  EXPECT_FALSE((*Sx)->runLoader(Span, U, Cache, Out));
  EXPECT_FALSE((*Sx)->runReader(Span, U, Cache, Out))
      << "a failed loader leaves no cache to read";
  EXPECT_TRUE((*Sx)->runLoader(Span, makeUniforms(Sc.G.Objects[0], {1, 2, 0.0}),
                               Cache, Out));
  EXPECT_FALSE((*Sx)->runReader(Span, U, Cache, Out));
  EXPECT_LT(T0.seconds(), 60) << "stopping must not take minutes";
}

TEST(SafetyTest, HugeCachesAreRefusedUpFront) {
  auto Sp = specialize(*phong(), {"lx"});
  ASSERT_TRUE(Sp);
  size_t Huge = maxCacheBytes() / (*Sp)->info().BytesPerPixel + 1;
  Result<CacheBuffer> C = (*Sp)->tryAllocateCache(Huge);
  ASSERT_FALSE(C);
  EXPECT_NE(C.message().find("MiB"), std::string::npos) << C.message();
  // A cache too small for the span is refused, not overrun.
  PixelSpan Span = gatherPixels(smallScene().G, 1);
  CacheBuffer Small = (*Sp)->allocateCache(Span.size() / 2);
  auto U = makeUniforms(smallScene().G.Objects[0], phong()->defaultValues());
  ColourPlanes Out;
  EXPECT_FALSE((*Sp)->runLoader(Span, U, Small, Out));
  EXPECT_FALSE((*Sp)->runReader(Span, U, Small, Out));
  // So is a uniform block of the wrong size.
  EXPECT_FALSE((*Sp)->runReader(Span, {1, 2, 3}, Small, Out));
}

/// Config is refused by specialize and compileOriginal, with a message
/// that contains Mention.
void expectRefused(const KernelConfig &Config, const std::string &Mention) {
  SpecializeOptions Opts;
  Opts.Kernel = Config;
  auto Sp = specialize(*phong(), {"lx"}, Opts);
  ASSERT_FALSE(Sp);
  EXPECT_NE(Sp.message().find(Mention), std::string::npos) << Sp.message();
  EXPECT_FALSE(compileOriginal(*phong(), Config));
}

/// Vector widths other than the targets' and interleave counts past 8.
TEST(SafetyTest, KernelConfigValuesOutOfRangeAreRefused) {
  for (unsigned Bits : {1u, 100u, 1024u}) {
    KernelConfig Config;
    Config.VectorBits = Bits;
    expectRefused(Config, "VectorBits is " + std::to_string(Bits));
  }
  for (unsigned Count : {9u, 64u}) {
    KernelConfig Config;
    Config.Interleave = Count;
    expectRefused(Config, "Interleave is " + std::to_string(Count));
  }
  KernelConfig Edges;
  Edges.VectorBits = 128;
  Edges.Interleave = 8;
  EXPECT_TRUE(compileOriginal(*phong(), Edges));
}

} // namespace
