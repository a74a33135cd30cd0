//===- shaderjit/GBuffer.h - The geometric image ----------------*- C++ -*-===//
///
/// \file
/// The geometric image of the paper's section 2.1: per pixel the visible
/// object, the depth and the surface normal at the pixel's centre, plus per
/// object the uniform standard inputs of its shader.
///
/// Conventions (docs/gbuffer.md):
///  - pixel (I, J) is column I (left to right) and row J (top to bottom);
///  - Depth is the reciprocal of the camera-space distance along the view axis
///    (a reverse-Z depth with the near plane at 1 and the far plane at
///    infinity), so that the standard shader input `view_inverse` is a plain
///    projective matrix: trans_vector(view_inverse, vec(I, J, Depth)) is the
///    world position of the surface point at the pixel's centre;
///  - normals are world-space, unit length, facing the eye;
///  - surface coordinates (S, T) are per shape (docs/gbuffer.md), (0, 0) at
///    the top-left corner of a texture image, with their screen-space
///    derivatives per pixel step (DsDx = dS/dI, DsDy = dS/dJ);
///  - matrices are 4x4, row-major, acting on column vectors.
///
//===----------------------------------------------------------------------===//
#ifndef SHADERJIT_GBUFFER_H
#define SHADERJIT_GBUFFER_H

#include "shaderjit/Plane.h"

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace shaderjit {

using Mat4 = std::array<double, 16>;

struct Vec3 {
  double X = 0, Y = 0, Z = 0;
};

Mat4 identityMatrix();
Mat4 multiply(const Mat4 &A, const Mat4 &B);
/// Inverse of a 4x4 matrix; returns false when it is singular.
bool invert(const Mat4 &M, Mat4 &Inverse);
/// The shader library's trans_vector: M * (P, 1) with the homogeneous divide.
Vec3 transformPoint(const Mat4 &M, const Vec3 &P);

/// The per-object uniform inputs of a shader.
struct ObjectGeometry {
  std::string Name;
  Vec3 EyePosition;
  Mat4 ViewInverse = identityMatrix();
  Mat4 ModelInverse = identityMatrix();
  Mat4 ShadeInverse = identityMatrix();
};

/// Object id of pixels that show no object. Object k (1-based) is
/// GBuffer::Objects[k - 1].
constexpr uint32_t NoObject = 0;

struct GBuffer {
  int Width = 0;
  int Height = 0;
  /// Width * Height entries each, row-major.
  Plane<uint32_t> ObjectId;
  Plane<float> Depth;
  Plane<float> NormalX, NormalY, NormalZ;
  /// Surface coordinates and their derivatives along a pixel step in I
  /// (x) and J (y); 0 where a shape has none.
  Plane<float> S, T, DsDx, DsDy, DtDx, DtDy;
  std::vector<ObjectGeometry> Objects;

  size_t pixelCount() const { return size_t(Width) * size_t(Height); }
  void resize(int W, int H);
};

/// One object's pixels compacted into contiguous structure-of-arrays spans:
/// the layout the pixel kernels loop over.
struct PixelSpan {
  Plane<int32_t> I, J;
  Plane<float> Depth, NormalX, NormalY, NormalZ;
  Plane<float> S, T, DsDx, DsDy, DtDx, DtDy;
  /// Index of each pixel in the full image (J * Width + I).
  Plane<uint32_t> PixelIndex;

  size_t size() const { return I.size(); }
};

/// Gathers the pixels of object Id in scan order.
PixelSpan gatherPixels(const GBuffer &G, uint32_t Id);

} // namespace shaderjit

#endif // SHADERJIT_GBUFFER_H
