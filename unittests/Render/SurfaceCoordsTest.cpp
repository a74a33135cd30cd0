//===- SurfaceCoordsTest.cpp - Surface coordinates in the G-buffer --------===//
///
/// \file
/// The S, T, DsDx, DsDy, DtDx, DtDy planes renderGBuffer fills, against
/// answers computed here in long double from docs/gbuffer.md: known (s, t)
/// on the sphere, the plane and every face of the box, the derivatives'
/// sign and size (exact for the planar maps, against finite differences of
/// neighbouring pixels on the sphere), the sphere's seam, mesh UV
/// interpolation, the default scene's torus and the committed vase, and
/// bit-identical G-buffers whatever the TBB thread count.
///
//===----------------------------------------------------------------------===//

#include "RenderTestUtil.h"

#include "shaderjit/Scene.h"

#include <tbb/global_control.h>

#include <algorithm>
#include <cmath>
#include <cstring>

using namespace shaderjit;
using namespace shaderjit::testing;

namespace {

const long double Pi = 3.14159265358979323846264L;

Scene oneObject(SceneObject::Shape Kind, Mat4 Transform, Vec3 Eye, Vec3 LookAt,
                Vec3 Up, int W, int H) {
  Scene S;
  S.Cam.Eye = Eye;
  S.Cam.LookAt = LookAt;
  S.Cam.Up = Up;
  S.Cam.FovY = 40;
  S.Cam.Width = W;
  S.Cam.Height = H;
  SceneObject O;
  O.Name = "thing";
  O.Kind = Kind;
  O.Transform = Transform;
  O.Shader = "phong";
  S.Objects.push_back(O);
  return S;
}

double length3(Vec3 V) { return std::sqrt(V.X * V.X + V.Y * V.Y + V.Z * V.Z); }

GBuffer render(const Scene &S) {
  Result<GBuffer> G = renderGBuffer(S);
  EXPECT_TRUE(bool(G)) << G.message();
  return G ? G.take() : GBuffer();
}

/// The sphere's (s, t) at object-space point P (docs/gbuffer.md).
void sphereST(long double X, long double Y, long double Z, long double &S,
              long double &T) {
  S = 0.5L + std::atan2(X, Z) / (2 * Pi);
  T = 0.5L - std::atan2(Y, std::hypot(X, Z)) / Pi;
}

/// Where the ray through pixel (I, J) meets the unit sphere at C (radius R).
bool sphereHit(const TestCamera &Cam, long double I, long double J, Vec3 C,
               double R, long double P[3]) {
  long double X = Cam.A * (I + 0.5L) + Cam.B, Y = Cam.C * (J + 0.5L) + Cam.E;
  long double D[3],
      O[3] = {Cam.Eye[0] - C.X, Cam.Eye[1] - C.Y, Cam.Eye[2] - C.Z};
  long double A = 0, B = 0, Cc = -(long double)R * R;
  for (int K = 0; K < 3; ++K) {
    D[K] = Cam.Right[K] * X + Cam.Up[K] * Y + Cam.Fwd[K];
    A += D[K] * D[K];
    B += O[K] * D[K];
    Cc += O[K] * O[K];
  }
  long double Disc = B * B - A * Cc;
  if (Disc < 0)
    return false;
  long double T = (-B - std::sqrt(Disc)) / A;
  for (int K = 0; K < 3; ++K)
    P[K] = (O[K] + T * D[K]) / R;
  return T > 0;
}

TEST(SurfaceCoordsTest, SphereCentrePixelFacingTheCamera) {
  // 63x63: the centre pixel's ray is the view axis, and it hits (0, 0, 1).
  Scene S = oneObject(SceneObject::Shape::Sphere, identityMatrix(), {0, 0, 5},
                      {0, 0, 0}, {0, 1, 0}, 63, 63);
  GBuffer G = render(S);
  size_t P = 31 * 63 + 31;
  ASSERT_EQ(G.ObjectId[P], 1u);
  EXPECT_NEAR(G.S[P], 0.5, 1e-7);
  EXPECT_NEAR(G.T[P], 0.5, 1e-7);
  // One pixel to the right is 4 A further along x on the tangent plane z = 1,
  // one pixel down 4 |C| lower: s grows to the right, t downwards.
  TestCamera Cam(S.Cam, 63, 63);
  long double Ds = std::atan(4 * Cam.A) / (2 * Pi);
  long double Dt = std::atan(-4 * Cam.C) / Pi;
  EXPECT_NEAR(G.DsDx[P], double(Ds), 1e-6 * double(Ds));
  EXPECT_NEAR(G.DtDy[P], double(Dt), 1e-6 * double(Dt));
  EXPECT_NEAR(G.DsDy[P], 0, 1e-9);
  EXPECT_NEAR(G.DtDx[P], 0, 1e-9);
}

TEST(SurfaceCoordsTest, SphereMatchesAnalyticEverywhere) {
  Vec3 C{0.2, 0.1, -0.5};
  double R = 1.3;
  Scene S = oneObject(SceneObject::Shape::Sphere, translateScale(C, R),
                      {0.3, 0.8, 4}, {0, 0, 0}, {0, 1, 0}, 96, 72);
  GBuffer G = render(S);
  TestCamera Cam(S.Cam, 96, 72);
  size_t Checked = 0, Compared = 0;
  for (int J = 0; J < 72; ++J)
    for (int I = 0; I < 96; ++I) {
      size_t P = size_t(J) * 96 + I;
      long double Hit[3];
      if (!G.ObjectId[P] || !sphereHit(Cam, I, J, C, R, Hit))
        continue;
      long double Se, Te;
      sphereST(Hit[0], Hit[1], Hit[2], Se, Te);
      ASSERT_GE(G.S[P], 0.0f);
      ASSERT_LT(G.S[P], 1.0f);
      ASSERT_GE(G.T[P], 0.0f);
      ASSERT_LE(G.T[P], 1.0f);
      EXPECT_NEAR(G.S[P], double(Se), 1e-6) << I << "," << J;
      EXPECT_NEAR(G.T[P], double(Te), 1e-6) << I << "," << J;
      ++Checked;
      // Against the change to the neighbours' (s, t), where the surface
      // faces the camera (the tangent plane is close to the sphere there).
      long double N[3] = {Hit[0], Hit[1], Hit[2]};
      Vec3 D = Cam.dir(I, J);
      long double Facing = -(N[0] * D.X + N[1] * D.Y + N[2] * D.Z) / length3(D);
      if (Facing < 0.6 || I + 1 >= 96 || J + 1 >= 72 || !G.ObjectId[P + 1] ||
          !G.ObjectId[P + 96])
        continue;
      double FdS = G.S[P + 1] - G.S[P], FdT = G.T[P + 96] - G.T[P];
      double FdSy = G.S[P + 96] - G.S[P], FdTx = G.T[P + 1] - G.T[P];
      // The neighbours are on the sphere, the differentials on the tangent
      // plane: they differ by the curvature over a pixel, a few percent.
      double Tol = 0.1 * std::max({std::fabs(FdS), std::fabs(FdT),
                                   std::fabs(FdSy), std::fabs(FdTx)}) +
                   1e-6;
      EXPECT_NEAR(G.DsDx[P], FdS, Tol) << I << "," << J;
      EXPECT_NEAR(G.DtDy[P], FdT, Tol) << I << "," << J;
      EXPECT_NEAR(G.DsDy[P], FdSy, Tol) << I << "," << J;
      EXPECT_NEAR(G.DtDx[P], FdTx, Tol) << I << "," << J;
      EXPECT_GT(G.DsDx[P], 0) << "s grows to the right";
      EXPECT_GT(G.DtDy[P], 0) << "t grows downwards";
      ++Compared;
    }
  EXPECT_GT(Checked, 1000u);
  EXPECT_GT(Compared, 500u);
}

TEST(SurfaceCoordsTest, SphereSeamWrapsTheDerivative) {
  // From behind (-z) the centre pixel looks at the seam s = 0 = 1.
  Scene S = oneObject(SceneObject::Shape::Sphere, identityMatrix(), {0, 0, -5},
                      {0, 0, 0}, {0, 1, 0}, 63, 63);
  GBuffer G = render(S);
  TestCamera Cam(S.Cam, 63, 63);
  long double Ds = std::atan(4 * Cam.A) / (2 * Pi);
  for (int I = 28; I <= 34; ++I) {
    size_t P = 31 * 63 + I;
    ASSERT_EQ(G.ObjectId[P], 1u);
    EXPECT_TRUE(G.S[P] < 0.03f || G.S[P] > 0.97f) << I << ": " << G.S[P];
    EXPECT_NEAR(G.DsDx[P], double(Ds), 0.05 * double(Ds))
        << I << ": the short way round";
  }
}

/// (s, t) and the derivatives at pixel P, and the expected ones.
void expectAt(const GBuffer &G, size_t P, double S, double T, double DsDx,
              double DsDy, double DtDx, double DtDy, double Tol = 1e-6) {
  ASSERT_NE(G.ObjectId[P], NoObject);
  EXPECT_NEAR(G.S[P], S, Tol);
  EXPECT_NEAR(G.T[P], T, Tol);
  EXPECT_NEAR(G.DsDx[P], DsDx, Tol);
  EXPECT_NEAR(G.DsDy[P], DsDy, Tol);
  EXPECT_NEAR(G.DtDx[P], DtDx, Tol);
  EXPECT_NEAR(G.DtDy[P], DtDy, Tol);
}

TEST(SurfaceCoordsTest, PlaneIsObjectSpaceXZ) {
  // The quad scaled by 0.8 and moved to (0.5, 0, -0.25), seen from 5 above
  // with -z at the top of the image: s = (x - 0.5) / 0.8, t = (z + 0.25) /
  // 0.8, and a pixel step is 5 A (or 5 |C|) in world space.
  const int W = 64, H = 48;
  Scene S =
      oneObject(SceneObject::Shape::Plane, translateScale({0.5, 0, -0.25}, 0.8),
                {0, 5, 0}, {0, 0, 0}, {0, 0, -1}, W, H);
  GBuffer G = render(S);
  TestCamera Cam(S.Cam, W, H);
  double StepX = double(5 * Cam.A) / 0.8, StepY = double(-5 * Cam.C) / 0.8;
  size_t Hits = 0;
  for (int J = 0; J < H; ++J)
    for (int I = 0; I < W; ++I) {
      size_t P = size_t(J) * W + I;
      if (!G.ObjectId[P])
        continue;
      Vec3 Hit = Cam.point(I, J, 5);
      expectAt(G, P, (Hit.X - 0.5) / 0.8, (Hit.Z + 0.25) / 0.8, StepX, 0, 0,
               StepY);
      ++Hits;
    }
  EXPECT_GT(Hits, 300u);
  // The object origin is at s = t = 0, the quad's corners at +-1.
  size_t Min = 0, Max = 0;
  for (size_t P = 0; P < G.pixelCount(); ++P)
    if (G.ObjectId[P]) {
      Min += G.S[P] < -0.9f && G.T[P] < -0.9f;
      Max += G.S[P] > 0.9f && G.T[P] > 0.9f;
    }
  EXPECT_GT(Min, 0u);
  EXPECT_GT(Max, 0u);
}

TEST(SurfaceCoordsTest, BoxFacesAreUprightSeenFromOutside) {
  // Each face from 5 away along its normal, with the up vector the face's
  // convention has at the top of the image (docs/gbuffer.md): the centre
  // pixel is the face's centre, s grows to the right and t downwards, by
  // exactly one pixel's footprint on the face (half of it: the face is 2
  // wide and s spans 1).
  struct Face {
    Vec3 Eye, Up;
  } Faces[] = {{{5, 0, 0}, {0, 1, 0}},  {{-5, 0, 0}, {0, 1, 0}},
               {{0, 5, 0}, {0, 0, -1}}, {{0, -5, 0}, {0, 0, 1}},
               {{0, 0, 5}, {0, 1, 0}},  {{0, 0, -5}, {0, 1, 0}}};
  for (const Face &F : Faces) {
    Scene S = oneObject(SceneObject::Shape::Box, identityMatrix(), F.Eye,
                        {0, 0, 0}, F.Up, 63, 63);
    GBuffer G = render(S);
    TestCamera Cam(S.Cam, 63, 63);
    SCOPED_TRACE(F.Eye.X + 2 * F.Eye.Y + 3 * F.Eye.Z);
    double StepX = double(4 * Cam.A) / 2, StepY = double(-4 * Cam.C) / 2;
    expectAt(G, 31 * 63 + 31, 0.5, 0.5, StepX, 0, 0, StepY);
    // A pixel up and to the right: larger s, smaller t.
    size_t P = 20 * 63 + 40;
    ASSERT_EQ(G.ObjectId[P], 1u);
    EXPECT_NEAR(G.S[P], 0.5 + 9 * StepX, 1e-6);
    EXPECT_NEAR(G.T[P], 0.5 - 11 * StepY, 1e-6);
    for (size_t Q = 0; Q < G.pixelCount(); ++Q)
      if (G.ObjectId[Q]) {
        ASSERT_GE(G.S[Q], 0.0f);
        ASSERT_LE(G.S[Q], 1.0f);
        ASSERT_GE(G.T[Q], 0.0f);
        ASSERT_LE(G.T[Q], 1.0f);
      }
  }
}

TEST(SurfaceCoordsTest, RotatedBoxFollowsItsObjectSpace) {
  // Turned 90 degrees about y, the box shows its +x face to a camera on +z,
  // upright as the +z face would be.
  Mat4 Turn = {0, 0, -1, 0, 0, 1, 0, 0, 1, 0, 0, 0, 0, 0, 0, 1};
  Scene S = oneObject(SceneObject::Shape::Box, Turn, {0, 0, 5}, {0, 0, 0},
                      {0, 1, 0}, 63, 63);
  GBuffer G = render(S);
  TestCamera Cam(S.Cam, 63, 63);
  double StepX = double(4 * Cam.A) / 2, StepY = double(-4 * Cam.C) / 2;
  expectAt(G, 31 * 63 + 31, 0.5, 0.5, StepX, 0, 0, StepY);
}

TriangleMesh quadMesh() {
  // [-1, 1]^2 in z = 0 with s = (x + 1) / 2, t = (1 - y) / 2, upright.
  TriangleMesh M;
  M.Positions = {-1, -1, 0, 1, -1, 0, 1, 1, 0, -1, 1, 0};
  M.Normals = {0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1};
  M.UVs = {0, 1, 1, 1, 1, 0, 0, 0};
  M.Triangles = {0, 1, 2, 0, 2, 3};
  return M;
}

TEST(SurfaceCoordsTest, MeshUVsInterpolate) {
  const int W = 64, H = 48;
  Scene S = oneObject(SceneObject::Shape::Mesh, identityMatrix(), {0, 0, 5},
                      {0, 0, 0}, {0, 1, 0}, W, H);
  S.Objects[0].Mesh = quadMesh();
  GBuffer G = render(S);
  TestCamera Cam(S.Cam, W, H);
  double StepX = double(5 * Cam.A) / 2, StepY = double(-5 * Cam.C) / 2;
  size_t Hits = 0;
  for (int J = 0; J < H; ++J)
    for (int I = 0; I < W; ++I) {
      size_t P = size_t(J) * W + I;
      if (!G.ObjectId[P])
        continue;
      Vec3 Hit = Cam.point(I, J, 5);
      expectAt(G, P, (Hit.X + 1) / 2, (1 - Hit.Y) / 2, StepX, 0, 0, StepY);
      ++Hits;
    }
  EXPECT_GT(Hits, 500u);

  // One triangle with arbitrary UVs: the barycentric blend, and the
  // derivatives its gradient gives.
  TriangleMesh M;
  M.Positions = {-1, -1, 0, 1, -1, 0, -1, 1, 0};
  M.UVs = {0.1f, 0.2f, 0.9f, 0.3f, 0.4f, 0.8f};
  M.Triangles = {0, 1, 2};
  S.Objects[0].Mesh = M;
  G = render(S);
  // s = 0.1 + 0.4 (x + 1) + 0.15 (y + 1), t = 0.2 + 0.05 (x + 1) + 0.3 (y + 1).
  Hits = 0;
  for (int J = 0; J < H; ++J)
    for (int I = 0; I < W; ++I) {
      size_t P = size_t(J) * W + I;
      if (!G.ObjectId[P])
        continue;
      Vec3 Hit = Cam.point(I, J, 5);
      double X = Hit.X + 1, Y = Hit.Y + 1, Sx = 2 * StepX, Sy = -2 * StepY;
      expectAt(G, P, 0.1 + 0.4 * X + 0.15 * Y, 0.2 + 0.05 * X + 0.3 * Y,
               0.4 * Sx, 0.15 * Sy, 0.05 * Sx, 0.3 * Sy);
      ++Hits;
    }
  EXPECT_GT(Hits, 200u);

  // Without UVs, every surface plane is 0.
  S.Objects[0].Mesh.UVs.clear();
  G = render(S);
  for (const Plane<float> *Surface :
       {&G.S, &G.T, &G.DsDx, &G.DsDy, &G.DtDx, &G.DtDy})
    EXPECT_EQ(*Surface, Plane<float>(G.pixelCount(), 0.0f));
}

TEST(SurfaceCoordsTest, TheDefaultScenesTorus) {
  Result<GBuffer> G = renderGBuffer(defaultScene(), 320, 243);
  ASSERT_TRUE(bool(G)) << G.message();
  uint32_t Torus = 5;
  ASSERT_EQ(G->Objects[Torus - 1].Name, "torus");
  float Lo[2] = {1, 1}, Hi[2] = {0, 0};
  size_t Pixels = 0;
  for (size_t P = 0; P < G->pixelCount(); ++P) {
    if (G->ObjectId[P] != Torus)
      continue;
    ++Pixels;
    float V[2] = {G->S[P], G->T[P]};
    for (int K = 0; K < 2; ++K) {
      ASSERT_GE(V[K], 0.0f);
      ASSERT_LE(V[K], 1.0f);
      Lo[K] = std::min(Lo[K], V[K]);
      Hi[K] = std::max(Hi[K], V[K]);
    }
    for (float D : {G->DsDx[P], G->DsDy[P], G->DtDx[P], G->DtDy[P]})
      ASSERT_TRUE(std::isfinite(D));
  }
  EXPECT_GT(Pixels, 1000u);
  // Seen from above, all the way round the ring and most of the tube.
  EXPECT_LT(Lo[0], 0.02f);
  EXPECT_GT(Hi[0], 0.98f);
  EXPECT_GT(Hi[1] - Lo[1], 0.4f);
}

TEST(SurfaceCoordsTest, TheCommittedVase) {
  Result<TriangleMesh> Vase =
      loadMesh(SHADERJIT_SOURCE_DIR "/scenes/textured/vase.gltf");
  ASSERT_TRUE(bool(Vase)) << Vase.message();
  Scene S = oneObject(SceneObject::Shape::Mesh, identityMatrix(), {0, 0.8, 3},
                      {0, 0.5, 0}, {0, 1, 0}, 81, 81);
  S.Objects[0].Mesh = Vase.take();
  GBuffer G = render(S);
  size_t Pixels = 0;
  for (size_t P = 0; P < G.pixelCount(); ++P) {
    if (!G.ObjectId[P])
      continue;
    ++Pixels;
    ASSERT_GE(G.S[P], 0.0f);
    ASSERT_LE(G.S[P], 1.0f);
    ASSERT_GE(G.T[P], 0.0f);
    ASSERT_LE(G.T[P], 1.0f);
  }
  EXPECT_GT(Pixels, 500u);
  // The centre column faces the camera at s = 0.5, with t growing down it.
  int I = 40;
  float Above = -1;
  for (int J = 0; J < 81; ++J) {
    size_t P = size_t(J) * 81 + I;
    if (!G.ObjectId[P])
      continue;
    EXPECT_NEAR(G.S[P], 0.5, 0.02) << J;
    EXPECT_GT(G.DtDy[P], 0) << J;
    EXPECT_GT(G.T[P], Above) << J;
    Above = G.T[P];
  }
}

bool samePlanes(const GBuffer &A, const GBuffer &B) {
  auto same = [](const auto &X, const auto &Y) {
    return X.size() == Y.size() &&
           std::memcmp(X.data(), Y.data(), X.size() * sizeof(X[0])) == 0;
  };
  return same(A.ObjectId, B.ObjectId) && same(A.Depth, B.Depth) &&
         same(A.NormalX, B.NormalX) && same(A.NormalY, B.NormalY) &&
         same(A.NormalZ, B.NormalZ) && same(A.S, B.S) && same(A.T, B.T) &&
         same(A.DsDx, B.DsDx) && same(A.DsDy, B.DsDy) && same(A.DtDx, B.DtDx) &&
         same(A.DtDy, B.DtDy);
}

TEST(SurfaceCoordsTest, SameBitsWhateverTheThreadCount) {
  Scene S = defaultScene();
  Result<TriangleMesh> Vase =
      loadMesh(SHADERJIT_SOURCE_DIR "/scenes/textured/vase.gltf");
  ASSERT_TRUE(bool(Vase)) << Vase.message();
  SceneObject V = S.Objects.back();
  V.Name = "vase";
  V.Mesh = Vase.take();
  V.Transform = translateScale({0.6, 0, 0.4}, 1.2);
  S.Objects.push_back(V);
  GBuffer G[3];
  for (int K = 0; K < 3; ++K) {
    tbb::global_control Threads(tbb::global_control::max_allowed_parallelism,
                                K == 0 ? 1 : 2);
    Result<GBuffer> R = renderGBuffer(S, 200, 150);
    ASSERT_TRUE(bool(R)) << R.message();
    G[K] = R.take();
  }
  EXPECT_TRUE(samePlanes(G[0], G[1]));
  EXPECT_TRUE(samePlanes(G[1], G[2]));
}

} // namespace
