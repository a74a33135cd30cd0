//===- PhongReferenceTest.cpp - Figure 1 through the JIT, bit for bit -----===//

#include "PhongReference.h"

#include "shaderjit/Engine.h"
#include "shaderjit/Shader.h"

#include "gtest/gtest.h"

#include <cstring>
#include <random>

using namespace shaderjit;

namespace {

/// A synthetic G-buffer span: random pixels, unit normals and depths.
PixelSpan randomSpan(size_t N, unsigned Seed) {
  std::mt19937 Rng(Seed);
  std::uniform_int_distribution<int> Pix(0, 1919);
  std::uniform_real_distribution<float> U(-1, 1), D(0.01f, 1.0f);
  PixelSpan S;
  for (size_t K = 0; K < N; ++K) {
    S.I.push_back(Pix(Rng));
    S.J.push_back(Pix(Rng) % 1080);
    S.Depth.push_back(D(Rng));
    float X = U(Rng), Y = U(Rng), Z = U(Rng);
    float L = std::sqrt(X * X + Y * Y + Z * Z) + 1e-3f;
    S.NormalX.push_back(X / L);
    S.NormalY.push_back(Y / L);
    S.NormalZ.push_back(Z / L);
    S.PixelIndex.push_back(uint32_t(K));
  }
  return S;
}

ObjectGeometry someGeometry() {
  ObjectGeometry G;
  G.EyePosition = {0.5, 1.5, 6};
  // A projective view inverse like the renderer's: w = depth.
  G.ViewInverse = {0.002, 0, 0, -1.9, 0, -0.002, 0, 1.1,
                   0,     0, 0, -1,   0, 0,      1, 0};
  return G;
}

bool sameBits(double A, double B) { return std::memcmp(&A, &B, 8) == 0; }

TEST(PhongReferenceTest, JITEqualsTheCppReferenceBitForBit) {
  auto S = Shader::compileFile(SHADERJIT_SOURCE_DIR "/shaders/phong.c");
  ASSERT_TRUE(S) << S.message();
  KernelConfig Config;
  Config.DoubleOutput = true;
  auto K = compileOriginal(**S, Config);
  ASSERT_TRUE(K) << K.message();

  PixelSpan Span = randomSpan(5000, 7);
  ObjectGeometry G = someGeometry();
  std::mt19937 Rng(3);
  for (int Trial = 0; Trial < 4; ++Trial) {
    std::vector<double> P = (*S)->defaultValues();
    if (Trial) {
      std::uniform_real_distribution<double> U(0, 1), L(-20, 20);
      for (int C = 0; C < 7; ++C)
        P[C] = U(Rng);
      P[3] = 1 + 199 * U(Rng);
      P[7] = L(Rng), P[8] = L(Rng), P[9] = L(Rng);
    }
    ColourPlanes Out;
    (*K)->run(Span, makeUniforms(G, P), Out);
    ASSERT_EQ(Out.R.size(), Span.size());
    size_t Mismatches = 0;
    for (size_t I = 0; I < Span.size(); ++I) {
      phongref::V3 Ref =
          phongref::phong(Span.I[I], Span.J[I],
                          {G.EyePosition.X, G.EyePosition.Y, G.EyePosition.Z},
                          {Span.NormalX[I], Span.NormalY[I], Span.NormalZ[I]},
                          Span.Depth[I], G.ViewInverse.data(), P.data());
      Mismatches += !sameBits(Ref.X, Out.R[I]) || !sameBits(Ref.Y, Out.G[I]) ||
                    !sameBits(Ref.Z, Out.B[I]);
    }
    EXPECT_EQ(Mismatches, 0u) << "trial " << Trial;
  }
}

TEST(PhongReferenceTest, FloatOutputIsTheRoundedDouble) {
  auto S = Shader::compileFile(SHADERJIT_SOURCE_DIR "/shaders/phong.c");
  ASSERT_TRUE(S);
  KernelConfig D;
  D.DoubleOutput = true;
  auto KD = compileOriginal(**S, D);
  auto KF = compileOriginal(**S, {});
  ASSERT_TRUE(KD && KF);
  PixelSpan Span = randomSpan(3000, 11);
  auto U = makeUniforms(someGeometry(), (*S)->defaultValues());
  ColourPlanes OD, OF;
  (*KD)->run(Span, U, OD);
  (*KF)->run(Span, U, OF);
  for (size_t I = 0; I < Span.size(); ++I)
    ASSERT_EQ(float(OD.R[I]), OF.Rf[I]);
}

} // namespace
