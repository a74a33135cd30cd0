//===- MathKernelTest.cpp - The math library in JIT'd kernels -------------===//
///
/// \file
/// The math library's contract inside shaders: every function gives the
/// same bits in a JIT-compiled, vectorized pixel kernel (vector body and
/// scalar remainder, exact mode) as the same source compiled
/// natively as scalar C (tools/shaderjit-ulp/Library.c), on arguments over
/// every exponent and the special values; noise gives the bits of Perlin's
/// reference implementation, written here. A specialization that splits
/// inside pow gives the original's bits.
///
//===----------------------------------------------------------------------===//

#include "Library.h"

#include "Frontend/Frontend.h"

#include "shaderjit/Check.h"
#include "shaderjit/Engine.h"
#include "shaderjit/Scene.h"
#include "shaderjit/Shader.h"

#include "gtest/gtest.h"

#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <xmmintrin.h>

using namespace shaderjit;

namespace {

/// Per-pixel arguments: x = depth * nx, y = ny * nz, computed in double from
/// float inputs, in the shader and here alike.
const char *ArgsSource = "  double x = depth * surface_normal.x;\n"
                         "  double y = surface_normal.y * surface_normal.z;\n";

double argX(const PixelSpan &S, size_t K) {
  return double(S.Depth[K]) * double(S.NormalX[K]);
}
double argY(const PixelSpan &S, size_t K) {
  return double(S.NormalY[K]) * double(S.NormalZ[K]);
}

/// A span whose floats cover every exponent (including subnormals), both
/// signs, and the special values, with a length that is not a multiple of
/// any vector width.
PixelSpan argumentSpan(size_t N) {
  std::mt19937_64 Rng(20261216);
  auto RandomFloat = [&] {
    uint32_t Bits = uint32_t(Rng());
    uint32_t Exp = Bits >> 24; // 0..255: subnormals to infinities
    Exp = Exp == 255 ? 254 : Exp;
    float F;
    uint32_t U = (Bits & 0x80000000u) | (Exp << 23) | (Bits & 0x7fffffu);
    std::memcpy(&F, &U, 4);
    return F;
  };
  const float Special[] = {0.0f,
                           -0.0f,
                           1.0f,
                           -1.0f,
                           0.5f,
                           2.0f,
                           std::numeric_limits<float>::infinity(),
                           -std::numeric_limits<float>::infinity(),
                           std::numeric_limits<float>::quiet_NaN(),
                           std::numeric_limits<float>::denorm_min(),
                           std::numeric_limits<float>::max(),
                           1.5707964f,
                           3.1415927f};
  PixelSpan S;
  for (size_t K = 0; K < N; ++K) {
    float V[4];
    for (float &F : V)
      F = K < 13 * 13 ? 0 : RandomFloat();
    if (K < 13 * 13) {
      // Every pair of special values as (x, y), with the other factor 1.
      V[0] = Special[K / 13];
      V[1] = 1.0f;
      V[2] = Special[K % 13];
      V[3] = 1.0f;
    } else if (K % 3 == 0) {
      // Moderate arguments, where shaders live.
      std::uniform_real_distribution<float> D(-8.0f, 8.0f);
      V[0] = D(Rng);
      V[1] = 1.0f;
      V[2] = D(Rng);
    }
    S.I.push_back(int32_t(K % 640));
    S.J.push_back(int32_t(K / 640));
    S.Depth.push_back(V[0]);
    S.NormalX.push_back(V[1]);
    S.NormalY.push_back(V[2]);
    S.NormalZ.push_back(V[3]);
    S.PixelIndex.push_back(uint32_t(K));
  }
  return S;
}

struct Case {
  const char *Name;
  const char *Call;
  double (*Native)(double, double);
};

double nExp(double X, double) { return ulp_sj_exp(X); }
double nLog(double X, double) { return ulp_sj_log(X); }
double nPow(double X, double Y) { return ulp_sj_pow(X, Y); }
double nSin(double X, double) { return ulp_sj_sin(X); }
double nCos(double X, double) { return ulp_sj_cos(X); }
double nTan(double X, double) { return ulp_sj_tan(X); }
double nAsin(double X, double) { return ulp_sj_asin(X); }
double nAcos(double X, double) { return ulp_sj_acos(X); }
double nAtan(double X, double) { return ulp_sj_atan(X); }
double nAtan2(double X, double Y) { return ulp_sj_atan2(X, Y); }

/// Perlin's reference implementation of his improved noise (SIGGRAPH 2002),
/// written here independently of the dialect's: the published permutation,
/// the plain gradient selection and C's int lattice. Its only change is the
/// lattice coordinate of huge, infinite and NaN points, which C leaves
/// undefined: the exact floor modulo 256, 0 for the non-finite.
namespace perlin {
const int Permutation[256] = {
    151, 160, 137, 91,  90,  15,  131, 13,  201, 95,  96,  53,  194, 233, 7,
    225, 140, 36,  103, 30,  69,  142, 8,   99,  37,  240, 21,  10,  23,  190,
    6,   148, 247, 120, 234, 75,  0,   26,  197, 62,  94,  252, 219, 203, 117,
    35,  11,  32,  57,  177, 33,  88,  237, 149, 56,  87,  174, 20,  125, 136,
    171, 168, 68,  175, 74,  165, 71,  134, 139, 48,  27,  166, 77,  146, 158,
    231, 83,  111, 229, 122, 60,  211, 133, 230, 220, 105, 92,  41,  55,  46,
    245, 40,  244, 102, 143, 54,  65,  25,  63,  161, 1,   216, 80,  73,  209,
    76,  132, 187, 208, 89,  18,  169, 200, 196, 135, 130, 116, 188, 159, 86,
    164, 100, 109, 198, 173, 186, 3,   64,  52,  217, 226, 250, 124, 123, 5,
    202, 38,  147, 118, 126, 255, 82,  85,  212, 207, 206, 59,  227, 47,  16,
    58,  17,  182, 189, 28,  42,  223, 183, 170, 213, 119, 248, 152, 2,   44,
    154, 163, 70,  221, 153, 101, 155, 167, 43,  172, 9,   129, 22,  39,  253,
    19,  98,  108, 110, 79,  113, 224, 232, 178, 185, 112, 104, 218, 246, 97,
    228, 251, 34,  242, 193, 238, 210, 144, 12,  191, 179, 162, 241, 81,  51,
    145, 235, 249, 14,  239, 107, 49,  192, 214, 31,  181, 199, 106, 157, 184,
    84,  204, 176, 115, 121, 50,  45,  127, 4,   150, 254, 138, 236, 205, 93,
    222, 114, 67,  29,  24,  72,  243, 141, 128, 195, 78,  66,  215, 61,  156,
    180};
int p(int I) { return Permutation[I & 255]; }
double fade(double T) { return T * T * T * (T * (T * 6 - 15) + 10); }
double lerp(double T, double A, double B) { return A + T * (B - A); }
double grad(int Hash, double X, double Y, double Z) {
  int H = Hash & 15;
  double U = H < 8 ? X : Y;
  double V = H < 4 ? Y : H == 12 || H == 14 ? X : Z;
  return ((H & 1) == 0 ? U : -U) + ((H & 2) == 0 ? V : -V);
}
int lattice(double F) {
  if (!std::isfinite(F))
    return 0;
  double R = std::fmod(F, 256.0);
  return int(R < 0 ? R + 256 : R);
}
double noise(double X, double Y, double Z) {
  double FX = std::floor(X), FY = std::floor(Y), FZ = std::floor(Z);
  int XI = lattice(FX), YI = lattice(FY), ZI = lattice(FZ);
  X -= FX;
  Y -= FY;
  Z -= FZ;
  double U = fade(X), V = fade(Y), W = fade(Z);
  int A = p(XI) + YI, AA = p(A) + ZI, AB = p(A + 1) + ZI;
  int B = p(XI + 1) + YI, BA = p(B) + ZI, BB = p(B + 1) + ZI;
  return lerp(
      W,
      lerp(V, lerp(U, grad(p(AA), X, Y, Z), grad(p(BA), X - 1, Y, Z)),
           lerp(U, grad(p(AB), X, Y - 1, Z), grad(p(BB), X - 1, Y - 1, Z))),
      lerp(V,
           lerp(U, grad(p(AA + 1), X, Y, Z - 1),
                grad(p(BA + 1), X - 1, Y, Z - 1)),
           lerp(U, grad(p(AB + 1), X, Y - 1, Z - 1),
                grad(p(BB + 1), X - 1, Y - 1, Z - 1))));
}
} // namespace perlin

/// x's moderate values spread over thousands of lattice cells in y and z.
double nNoise(double X, double Y) {
  return perlin::noise(X, X * 37.0 + Y, X * 113.0);
}

const Case Cases[] = {
    {"exp", "exp(x)", nExp},
    {"log", "log(x)", nLog},
    {"pow", "pow(x, y)", nPow},
    {"sin", "sin(x)", nSin},
    {"cos", "cos(x)", nCos},
    {"tan", "tan(x)", nTan},
    {"asin", "asin(x)", nAsin},
    {"acos", "acos(x)", nAcos},
    {"atan", "atan(x)", nAtan},
    {"atan2", "atan2(x, y)", nAtan2},
    {"noise", "noise(vec(x, x * 37.0 + y, x * 113.0))", nNoise},
};

/// A shader whose red is Call on the arguments x, y and the parameter s.
std::string shaderFor(const std::string &Call) {
  return std::string("void Math(int i, int j, Vec eye_position, "
                     "Vec surface_normal, Flt depth, Matrix view_inverse, "
                     "Matrix model_inverse, Matrix shade_inverse, "
                     "PImageStruct dib, double s) {\n") +
         ArgsSource + "  double r = " + Call +
         ";\n  SetPixelColor(i, j, vec(r, x, s), dib);\n}\n";
}

bool sameBits(double A, double B) { return std::memcmp(&A, &B, 8) == 0; }

class MathKernelTest : public ::testing::TestWithParam<Case> {};

/// Both forms of the exact products: the host's (FMA on an FMA host) and
/// Dekker's split, which a CPU without FMA runs.
TEST_P(MathKernelTest, JITVectorKernelMatchesNativeScalarBitForBit) {
  const Case &C = GetParam();
  PixelSpan Span = argumentSpan(20011);
  for (ExactProducts Products : {ExactProducts::Host, ExactProducts::Split}) {
    SCOPED_TRACE(Products == ExactProducts::Host ? "host products"
                                                 : "split products");
    auto S = compileShaderSource(shaderFor(C.Call), std::string(C.Name) + ".c",
                                 Products);
    ASSERT_TRUE(S) << S.message();
    KernelConfig Config;
    Config.DoubleOutput = true;
    auto K = compileOriginal(**S, Config);
    ASSERT_TRUE(K) << K.message();
    ColourPlanes Out;
    ASSERT_TRUE((*K)->run(Span, makeUniforms(ObjectGeometry(), {1.0}), Out));
    unsigned Bad = 0;
    for (size_t P = 0; P < Span.size(); ++P) {
      double X = argX(Span, P), Y = argY(Span, P);
      ASSERT_TRUE(sameBits(Out.G[P], X)) << "argument differs at pixel " << P;
      double Want = C.Native(X, Y);
      // Kernels store every NaN as the canonical quiet NaN.
      Want = std::isnan(Want) ? std::numeric_limits<double>::quiet_NaN() : Want;
      if (!sameBits(Out.R[P], Want) && ++Bad <= 5)
        ADD_FAILURE() << C.Name << "(" << std::hexfloat << X << ", " << Y
                      << "): kernel " << Out.R[P] << ", native " << Want;
    }
    EXPECT_EQ(Bad, 0u);
  }
}

INSTANTIATE_TEST_SUITE_P(Library, MathKernelTest, ::testing::ValuesIn(Cases),
                         [](const auto &Info) {
                           return std::string(Info.param.Name);
                         });

/// pow split by the specializer: the reader computes only the exp part from
/// the cached logarithm, and still gives the original's bits.
TEST(MathKernelSplitTest, PowSpecializedOnItsExponentMatchesOriginal) {
  auto S = Shader::compileSource(shaderFor("pow(x, s)"), "p.c");
  ASSERT_TRUE(S) << S.message();
  SpecializeOptions Opts;
  Opts.Kernel.DoubleOutput = true;
  auto Sp = specialize(**S, {"s"}, Opts);
  ASSERT_TRUE(Sp) << Sp.message();
  EXPECT_FALSE((*Sp)->info().ReaderIsOriginal) << (*Sp)->info().Reason;
  auto K = compileOriginal(**S, Opts.Kernel);
  ASSERT_TRUE(K) << K.message();
  PixelSpan Span = argumentSpan(5003);
  std::vector<std::vector<double>> Exponents;
  for (double E : {20.0, 1.0, 0.0, -3.0, 2.5, 199.0, 1e300, -0.0,
                   std::numeric_limits<double>::infinity(),
                   std::numeric_limits<double>::quiet_NaN()})
    Exponents.push_back({E});
  auto Check =
      checkSpecialization(**Sp, **K, Span, ObjectGeometry(), {20.0}, Exponents);
  ASSERT_TRUE(Check) << Check.message();
  EXPECT_TRUE(Check->Loader.exact());
  for (size_t N = 0; N < Exponents.size(); ++N)
    EXPECT_TRUE(Check->Readers[N].exact()) << "exponent " << Exponents[N][0];
}

} // namespace

namespace {

/// The paper's example, inside pow: Phong's reader on `specular` computes
/// exp(specular * log(n_dot_h)) from the cached logarithm and calls nothing
/// but the exact product's fused multiply-add (on FMA hosts).
TEST(MathKernelSplitTest, PhongSpecularReaderCallsNoPow) {
  auto S = Shader::compileSource(*Shader::shippedSource("phong"), "phong.c");
  ASSERT_TRUE(S) << S.message();
  SpecializeOptions Opts;
  Opts.KeepIR = true;
  auto Sp = specialize(**S, {"specular"}, Opts);
  ASSERT_TRUE(Sp) << Sp.message();
  const SpecializationInfo &Info = (*Sp)->info();
  ASSERT_FALSE(Info.ReaderIsOriginal || Info.Unspecialized) << Info.Reason;
  EXPECT_EQ(Info.ReaderIR.find("pow"), std::string::npos);
  for (size_t At = Info.ReaderIR.find("call "); At != std::string::npos;
       At = Info.ReaderIR.find("call ", At + 1))
    EXPECT_EQ(Info.ReaderIR.compare(At, 26, "call double @llvm.fma.f64("), 0)
        << Info.ReaderIR.substr(At, 60);
  // The loader computes the logarithm; the reader reads it, and two tests
  // of the base as booleans.
  EXPECT_NE(Info.LoaderIR.find("store double"), std::string::npos);
  EXPECT_EQ(Info.BytesPerPixel, 26u);
}

/// The shipped shaders with the host's exact products and with the split
/// ones give the same images, unspecialized and through loader and reader
/// (on an FMA host the two are different code).
TEST(MathKernelSplitTest, ExactProductsFusedOrSplitGiveTheSameImages) {
  auto G = renderGBuffer(defaultScene(), 160, 120);
  ASSERT_TRUE(G) << G.message();
  PixelSpan Floor = gatherPixels(*G, 1);
  ASSERT_GT(Floor.size(), 1000u);
  struct Case {
    const char *Shader;
    const char *Param;
  } Cases[] = {{"phong", "specular"}, {"phong", "lx"}, {"texture", "specular"}};
  KernelConfig Config;
  Config.DoubleOutput = true;
  SpecializeOptions Opts;
  Opts.Kernel = Config;
  for (const Case &C : Cases) {
    SCOPED_TRACE(std::string(C.Shader) + " on " + C.Param);
    ColourPlanes Out[2][2];
    std::string Hash[2];
    for (int K = 0; K < 2; ++K) {
      auto S = compileShaderSource(
          *Shader::shippedSource(C.Shader), std::string(C.Shader) + ".c",
          K ? ExactProducts::Split : ExactProducts::Host);
      ASSERT_TRUE(S) << S.message();
      Hash[K] = (*S)->irHash();
      std::vector<double> Loaded = (*S)->defaultValues(), Moved = Loaded;
      int Index = (*S)->findParam(C.Param);
      Moved[Index] = (*S)->params()[Index].at(0.8);
      std::vector<double> U0 = makeUniforms(G->Objects[0], Loaded),
                          U1 = makeUniforms(G->Objects[0], Moved);
      auto O = compileOriginal(**S, Config);
      auto Sp = specialize(**S, {C.Param}, Opts);
      ASSERT_TRUE(O && Sp);
      ASSERT_TRUE((*O)->run(Floor, U1, Out[K][0]));
      CacheBuffer Cache = (*Sp)->allocateCache(Floor.size());
      ASSERT_TRUE((*Sp)->runLoader(Floor, U0, Cache, Out[K][1]));
      ASSERT_TRUE((*Sp)->runReader(Floor, U1, Cache, Out[K][1]));
    }
    if (hostFusesExactProducts())
      EXPECT_NE(Hash[0], Hash[1]) << "an FMA host compiles the fused form";
    for (int Kernel = 0; Kernel < 2; ++Kernel)
      EXPECT_TRUE(comparePlanes(Out[0][Kernel], Out[1][Kernel]).exact())
          << (Kernel ? "loader and reader" : "original");
  }
}

} // namespace

namespace {

/// Kernels keep subnormals whatever floating-point environment the calling
/// thread (or a pool thread) was left in: a library that sets flush-to-zero
/// and denormals-are-zero must not change a shader's bits.
TEST(MathKernelEnvironmentTest, FlushToZeroOnTheCallingThreadChangesNothing) {
  auto S = Shader::compileSource(shaderFor("pow(x, y)"), "pow.c");
  ASSERT_TRUE(S) << S.message();
  KernelConfig Config;
  Config.DoubleOutput = true;
  auto K = compileOriginal(**S, Config);
  ASSERT_TRUE(K) << K.message();
  PixelSpan Span = argumentSpan(3001); // one chunk: runs on this thread
  std::vector<double> U = makeUniforms(ObjectGeometry(), {1.0});
  ColourPlanes Want, Got;
  ASSERT_TRUE((*K)->run(Span, U, Want));
  unsigned Saved = _mm_getcsr();
  _mm_setcsr(Saved | 0x8040); // FTZ | DAZ
  bool Ran = bool((*K)->run(Span, U, Got));
  unsigned After = _mm_getcsr();
  _mm_setcsr(Saved);
  ASSERT_TRUE(Ran);
  EXPECT_EQ(After, Saved | 0x8040) << "the caller's environment is restored";
  EXPECT_EQ(std::memcmp(Want.R.data(), Got.R.data(), Span.size() * 8), 0);
  EXPECT_EQ(std::memcmp(Want.G.data(), Got.G.data(), Span.size() * 8), 0);
}

} // namespace
