//===- GBufferTest.cpp - Matrices, pixel gathering, diagnostics -----------===//
///
/// \file
/// Unit tests of the matrix helpers, GBuffer::resize, gatherPixels and the
/// diagnostic formatting.
///
//===----------------------------------------------------------------------===//

#include "shaderjit/GBuffer.h"
#include "shaderjit/Diagnostic.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace shaderjit;

namespace {

double maxError(const Mat4 &A, const Mat4 &B) {
  double E = 0;
  for (int K = 0; K < 16; ++K)
    E = std::max(E, std::fabs(A[K] - B[K]));
  return E;
}

TEST(MatrixTest, IdentityAndMultiply) {
  Mat4 I = identityMatrix();
  Mat4 A = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16};
  EXPECT_EQ(multiply(I, A), A);
  EXPECT_EQ(multiply(A, I), A);
  Mat4 B = {2, 0, 0, 1, 0, 3, 0, 2, 0, 0, 4, 3, 0, 0, 0, 1};
  // Row-major: (A*B)[0][3] = 1*1 + 2*2 + 3*3 + 4*1.
  Mat4 AB = multiply(A, B);
  EXPECT_EQ(AB[3], 18);
  EXPECT_EQ(AB[0], 2);
  EXPECT_EQ(AB[5], 18);
}

TEST(MatrixTest, InvertGeneral) {
  Mat4 M = {0.5, -1.25, 2,   3, 0.75, 0.1,  -0.3, -2, //
            1.5, 2.5,   0.2, 1, 0.01, 0.02, 0.3,  1.7};
  Mat4 Inv;
  ASSERT_TRUE(invert(M, Inv));
  EXPECT_LT(maxError(multiply(M, Inv), identityMatrix()), 1e-13);
  EXPECT_LT(maxError(multiply(Inv, M), identityMatrix()), 1e-13);
}

TEST(MatrixTest, InvertNeedsPivoting) {
  // A zero in the top-left corner: fails without row exchanges.
  Mat4 M = {0, 1, 0, 0, 1, 0, 0, 0, 0, 0, 0, 2, 0, 0, 4, 0};
  Mat4 Inv;
  ASSERT_TRUE(invert(M, Inv));
  EXPECT_EQ(multiply(M, Inv), identityMatrix());
}

TEST(MatrixTest, InvertScaleTranslateIsExact) {
  Mat4 M = {2, 0, 0, 3, 0, 4, 0, -5, 0, 0, 0.5, 7, 0, 0, 0, 1};
  Mat4 Inv;
  ASSERT_TRUE(invert(M, Inv));
  Mat4 Expected = {0.5, 0, 0, -1.5, 0, 0.25, 0, 1.25, 0, 0, 2, -14, 0, 0, 0, 1};
  EXPECT_EQ(Inv, Expected);
}

TEST(MatrixTest, InvertRejectsSingular) {
  Mat4 Inv = identityMatrix();
  Mat4 Zero{};
  EXPECT_FALSE(invert(Zero, Inv));
  Mat4 Flat = {1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
  EXPECT_FALSE(invert(Flat, Inv));
  Mat4 Rank3 = {1, 2, 3, 4, 2, 4, 6, 8, 0, 1, 0, 0, 0, 0, 0, 1};
  EXPECT_FALSE(invert(Rank3, Inv));
  Mat4 NaN = identityMatrix();
  NaN[5] = std::nan("");
  EXPECT_FALSE(invert(NaN, Inv));
  EXPECT_EQ(Inv, identityMatrix()) << "failure leaves the output alone";
}

TEST(MatrixTest, TransformPointDividesByW) {
  Mat4 M = {1, 0, 0, 1, 0, 1, 0, 2, 0, 0, 1, 3, 0, 0, 0, 2};
  Vec3 P = transformPoint(M, {1, 2, 3});
  EXPECT_EQ(P.X, 1);
  EXPECT_EQ(P.Y, 2);
  EXPECT_EQ(P.Z, 3);
}

TEST(GBufferTest, ResizeClears) {
  GBuffer G;
  G.resize(3, 2);
  EXPECT_EQ(G.pixelCount(), 6u);
  EXPECT_EQ(G.ObjectId.size(), 6u);
  EXPECT_EQ(G.Depth.size(), 6u);
  EXPECT_EQ(G.NormalZ.size(), 6u);
  G.ObjectId[4] = 7;
  G.resize(2, 2);
  EXPECT_EQ(G.ObjectId, Plane<uint32_t>(4, NoObject));
}

TEST(GBufferTest, GatherPixelsInScanOrder) {
  GBuffer G;
  G.resize(4, 3);
  for (size_t P = 0; P < G.pixelCount(); ++P) {
    G.ObjectId[P] = P % 3 == 0 ? 2 : 1;
    G.Depth[P] = float(P);
    G.NormalX[P] = float(P) + 0.25f;
    G.NormalY[P] = float(P) + 0.5f;
    G.NormalZ[P] = float(P) + 0.75f;
  }
  PixelSpan S = gatherPixels(G, 2);
  ASSERT_EQ(S.size(), 4u);
  Plane<uint32_t> Expected = {0, 3, 6, 9};
  EXPECT_EQ(S.PixelIndex, Expected);
  for (size_t K = 0; K < S.size(); ++K) {
    uint32_t P = S.PixelIndex[K];
    EXPECT_EQ(S.I[K], int32_t(P % 4));
    EXPECT_EQ(S.J[K], int32_t(P / 4));
    EXPECT_EQ(S.Depth[K], float(P));
    EXPECT_EQ(S.NormalX[K], float(P) + 0.25f);
    EXPECT_EQ(S.NormalY[K], float(P) + 0.5f);
    EXPECT_EQ(S.NormalZ[K], float(P) + 0.75f);
  }
  EXPECT_EQ(gatherPixels(G, 1).size(), 8u);
  EXPECT_EQ(gatherPixels(G, 5).size(), 0u);
  EXPECT_EQ(gatherPixels(GBuffer(), 1).size(), 0u);
}

TEST(DiagnosticTest, FormatsLikeClang) {
  EXPECT_EQ(Diagnostic::error("a.c", "bad", 3, 7).str(), "a.c:3:7: error: bad");
  EXPECT_EQ(Diagnostic::error("a.c", "bad", 3).str(), "a.c:3: error: bad");
  EXPECT_EQ(Diagnostic::error("a.c", "bad").str(), "a.c: error: bad");
  EXPECT_EQ(Diagnostic::error("", "bad").str(), "error: bad");
  Diagnostic W = Diagnostic::error("s.json", "hm");
  W.Severity = Diagnostic::Level::Warning;
  EXPECT_EQ(W.str(), "s.json: warning: hm");
  Diagnostic N = W;
  N.Severity = Diagnostic::Level::Note;
  EXPECT_EQ(N.str(), "s.json: note: hm");
  EXPECT_FALSE(hasErrors({W, N}));
  EXPECT_TRUE(hasErrors({W, Diagnostic::error("x", "y")}));
  EXPECT_EQ(formatDiagnostics({W, N}),
            "s.json: warning: hm\ns.json: note: hm\n");
}

TEST(DiagnosticTest, ResultHoldsValueOrDiagnostics) {
  Result<int> R(5);
  ASSERT_TRUE(bool(R));
  EXPECT_EQ(*R, 5);
  Result<int> E(Diagnostic::error("f", "m"));
  EXPECT_FALSE(bool(E));
  EXPECT_EQ(E.message(), "f: error: m\n");
}

} // namespace
