//===- GBuffer.cpp - Matrices and the geometric image ---------------------===//
///
/// \file
/// The 4x4 matrix helpers of the public API and the G-buffer's pixel
/// gathering. Matrices are row-major and act on column vectors.
///
/// invert() is Gauss-Jordan elimination with partial pivoting in double:
///  1. scale-free singularity test: a pivot smaller than 1e-14 times the
///     largest entry of the matrix means the matrix is (numerically) singular;
///  2. eliminate column by column, swapping in the largest remaining pivot;
///  3. reject a result that is not finite.
///
//===----------------------------------------------------------------------===//

#include "shaderjit/GBuffer.h"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <utility>

namespace shaderjit {

Mat4 identityMatrix() {
  return {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
}

Mat4 multiply(const Mat4 &A, const Mat4 &B) {
  Mat4 R{};
  for (int Row = 0; Row < 4; ++Row)
    for (int Col = 0; Col < 4; ++Col) {
      double S = 0;
      for (int K = 0; K < 4; ++K)
        S += A[Row * 4 + K] * B[K * 4 + Col];
      R[Row * 4 + Col] = S;
    }
  return R;
}

bool invert(const Mat4 &M, Mat4 &Inverse) {
  double Scale = 0;
  for (double V : M) {
    if (!std::isfinite(V))
      return false;
    Scale = std::max(Scale, std::fabs(V));
  }
  if (Scale == 0)
    return false;

  double A[4][8];
  for (int R = 0; R < 4; ++R)
    for (int C = 0; C < 4; ++C) {
      A[R][C] = M[R * 4 + C];
      A[R][C + 4] = R == C ? 1.0 : 0.0;
    }

  for (int Col = 0; Col < 4; ++Col) {
    int Pivot = Col;
    for (int R = Col + 1; R < 4; ++R)
      if (std::fabs(A[R][Col]) > std::fabs(A[Pivot][Col]))
        Pivot = R;
    if (!(std::fabs(A[Pivot][Col]) > 1e-14 * Scale))
      return false;
    if (Pivot != Col)
      for (int C = 0; C < 8; ++C)
        std::swap(A[Pivot][C], A[Col][C]);
    double Inv = 1.0 / A[Col][Col];
    for (int C = 0; C < 8; ++C)
      A[Col][C] *= Inv;
    // Exact 1 on the diagonal keeps identity-like inputs exact.
    A[Col][Col] = 1.0;
    for (int R = 0; R < 4; ++R) {
      if (R == Col || A[R][Col] == 0)
        continue;
      double F = A[R][Col];
      for (int C = 0; C < 8; ++C)
        A[R][C] -= F * A[Col][C];
      A[R][Col] = 0.0;
    }
  }

  Mat4 R;
  for (int Row = 0; Row < 4; ++Row)
    for (int C = 0; C < 4; ++C) {
      R[Row * 4 + C] = A[Row][C + 4];
      if (!std::isfinite(R[Row * 4 + C]))
        return false;
    }
  Inverse = R;
  return true;
}

Vec3 transformPoint(const Mat4 &M, const Vec3 &P) {
  double X = M[0] * P.X + M[1] * P.Y + M[2] * P.Z + M[3];
  double Y = M[4] * P.X + M[5] * P.Y + M[6] * P.Z + M[7];
  double Z = M[8] * P.X + M[9] * P.Y + M[10] * P.Z + M[11];
  double W = M[12] * P.X + M[13] * P.Y + M[14] * P.Z + M[15];
  return {X / W, Y / W, Z / W};
}

void GBuffer::resize(int W, int H) {
  Width = std::max(W, 0);
  Height = std::max(H, 0);
  size_t N = pixelCount();
  ObjectId.assign(N, NoObject);
  Depth.assign(N, 0.0f);
  NormalX.assign(N, 0.0f);
  NormalY.assign(N, 0.0f);
  NormalZ.assign(N, 0.0f);
  for (Plane<float> *P : {&S, &T, &DsDx, &DsDy, &DtDx, &DtDy})
    P->assign(N, 0.0f);
}

PixelSpan gatherPixels(const GBuffer &G, uint32_t Id) {
  PixelSpan S;
  size_t N = std::min(G.pixelCount(), G.ObjectId.size());
  if (G.Depth.size() < N || G.NormalX.size() < N || G.NormalY.size() < N ||
      G.NormalZ.size() < N)
    return S;
  // Surface coordinates are optional in a G-buffer (an imported EXR may
  // have none): missing planes read as 0.
  const Plane<float> *Surface[] = {&G.S,    &G.T,    &G.DsDx,
                                   &G.DsDy, &G.DtDx, &G.DtDy};
  Plane<float> *SpanSurface[] = {&S.S,    &S.T,    &S.DsDx,
                                 &S.DsDy, &S.DtDx, &S.DtDy};
  size_t Count = std::count(G.ObjectId.begin(), G.ObjectId.begin() + N, Id);
  S.I.reserve(Count);
  S.J.reserve(Count);
  S.Depth.reserve(Count);
  S.NormalX.reserve(Count);
  S.NormalY.reserve(Count);
  S.NormalZ.reserve(Count);
  S.PixelIndex.reserve(Count);
  for (Plane<float> *P : SpanSurface)
    P->reserve(Count);
  for (size_t P = 0; P < N; ++P) {
    if (G.ObjectId[P] != Id)
      continue;
    S.I.push_back(int32_t(P % size_t(G.Width)));
    S.J.push_back(int32_t(P / size_t(G.Width)));
    S.Depth.push_back(G.Depth[P]);
    S.NormalX.push_back(G.NormalX[P]);
    S.NormalY.push_back(G.NormalY[P]);
    S.NormalZ.push_back(G.NormalZ[P]);
    S.PixelIndex.push_back(uint32_t(P));
    for (size_t K = 0; K < std::size(Surface); ++K)
      SpanSurface[K]->push_back(
          Surface[K]->size() == G.pixelCount() ? (*Surface[K])[P] : 0.0f);
  }
  return S;
}

} // namespace shaderjit
