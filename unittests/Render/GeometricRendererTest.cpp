//===- GeometricRendererTest.cpp - Embree primary-ray renderer tests ------===//
///
/// \file
/// renderGBuffer against analytic answers computed here in long double:
/// sphere, plane and box depths and normals at known pixels, id masks and
/// their symmetry, world-position reconstruction through view_inverse for
/// every hit pixel, mesh normal interpolation, the default scene's
/// composition, and the up-front size checks.
///
//===----------------------------------------------------------------------===//

#include "RenderTestUtil.h"

#include "shaderjit/Scene.h"

#include <cmath>
#include <map>

using namespace shaderjit;
using namespace shaderjit::testing;

namespace {

SceneObject object(const char *Name, SceneObject::Shape Kind, Mat4 Transform) {
  SceneObject O;
  O.Name = Name;
  O.Kind = Kind;
  O.Transform = Transform;
  O.Shader = "phong";
  return O;
}

Scene sphereScene(int W, int H) {
  Scene S;
  S.Cam.Eye = {0, 0, 5};
  S.Cam.LookAt = {0, 0, 0};
  S.Cam.Up = {0, 1, 0};
  S.Cam.FovY = 40;
  S.Cam.Width = W;
  S.Cam.Height = H;
  S.Objects.push_back(
      object("ball", SceneObject::Shape::Sphere, identityMatrix()));
  return S;
}

/// Nearest positive root of |Eye + t Dir - C|^2 = R^2, in long double.
bool sphereHit(const TestCamera &Cam, int I, int J, Vec3 C, double R,
               long double &T) {
  Vec3 D = Cam.dir(I, J);
  long double O[3] = {Cam.Eye[0] - C.X, Cam.Eye[1] - C.Y, Cam.Eye[2] - C.Z};
  long double Dv[3] = {D.X, D.Y, D.Z};
  long double A = 0, B = 0, Cc = -(long double)R * R;
  for (int K = 0; K < 3; ++K) {
    A += Dv[K] * Dv[K];
    B += O[K] * Dv[K];
    Cc += O[K] * O[K];
  }
  long double Disc = B * B - A * Cc;
  if (Disc < 0)
    return false;
  T = (-B - std::sqrt(Disc)) / A;
  return T > 0;
}

float normalLength(const GBuffer &G, size_t P) {
  return std::sqrt(G.NormalX[P] * G.NormalX[P] + G.NormalY[P] * G.NormalY[P] +
                   G.NormalZ[P] * G.NormalZ[P]);
}

TEST(GeometricRendererTest, SphereCentrePixel) {
  Scene S = sphereScene(101, 101);
  Result<GBuffer> G = renderGBuffer(S);
  ASSERT_TRUE(bool(G)) << G.message();
  size_t P = 50 * 101 + 50;
  EXPECT_EQ(G->ObjectId[P], 1u);
  // The centre ray hits (0, 0, 1) at camera distance 4.
  EXPECT_EQ(G->Depth[P], 0.25f);
  EXPECT_NEAR(G->NormalX[P], 0, 1e-7);
  EXPECT_NEAR(G->NormalY[P], 0, 1e-7);
  EXPECT_EQ(G->NormalZ[P], 1.0f);
  // Corners show nothing.
  EXPECT_EQ(G->ObjectId[0], NoObject);
  EXPECT_EQ(G->Depth[0], 0.0f);
  EXPECT_EQ(G->NormalZ[0], 0.0f);
}

TEST(GeometricRendererTest, SphereMatchesAnalyticEverywhere) {
  Scene S = sphereScene(96, 72);
  S.Cam.Eye = {0.3, -0.2, 4};
  S.Objects[0].Transform = translateScale({0.2, 0.1, -0.5}, 1.3);
  Result<GBuffer> G = renderGBuffer(S);
  ASSERT_TRUE(bool(G)) << G.message();
  TestCamera Cam(S.Cam, 96, 72);
  size_t Hits = 0;
  for (int J = 0; J < 72; ++J)
    for (int I = 0; I < 96; ++I) {
      size_t P = size_t(J) * 96 + I;
      long double T;
      bool Expected = sphereHit(Cam, I, J, {0.2, 0.1, -0.5}, 1.3, T);
      ASSERT_EQ(G->ObjectId[P], Expected ? 1u : 0u) << I << "," << J;
      if (!Expected)
        continue;
      ++Hits;
      // The pixel ray is in camera-z units, so the ray parameter is z_cam.
      EXPECT_EQ(G->Depth[P], float(1 / T)) << I << "," << J;
      Vec3 Hit = Cam.point(I, J, T);
      Vec3 N{(Hit.X - 0.2) / 1.3, (Hit.Y - 0.1) / 1.3, (Hit.Z + 0.5) / 1.3};
      EXPECT_NEAR(G->NormalX[P], N.X, 1e-6);
      EXPECT_NEAR(G->NormalY[P], N.Y, 1e-6);
      EXPECT_NEAR(G->NormalZ[P], N.Z, 1e-6);
    }
  EXPECT_GT(Hits, 1000u);
}

TEST(GeometricRendererTest, SphereMaskIsSymmetric) {
  Result<GBuffer> G = renderGBuffer(sphereScene(80, 60));
  ASSERT_TRUE(bool(G)) << G.message();
  size_t Count = 0;
  for (int J = 0; J < 60; ++J)
    for (int I = 0; I < 80; ++I) {
      uint32_t Id = G->ObjectId[size_t(J) * 80 + I];
      Count += Id == 1;
      EXPECT_EQ(Id, G->ObjectId[size_t(J) * 80 + (79 - I)]) << I << "," << J;
      EXPECT_EQ(Id, G->ObjectId[size_t(59 - J) * 80 + I]) << I << "," << J;
    }
  // The silhouette's angular radius is asin(1/5); in pixels of a 40 degree
  // field over 60 rows: r = tan(asin(0.2)) / tan(20 deg) * 30.
  double R = std::tan(std::asin(0.2)) / std::tan(20 * M_PI / 180) * 30;
  EXPECT_NEAR(double(Count), M_PI * R * R, 0.03 * M_PI * R * R);
  EXPECT_EQ(gatherPixels(*G, 1).size(), Count);
}

TEST(GeometricRendererTest, PlaneSeenFromAbove) {
  Scene S;
  S.Cam.Eye = {0, 3, 0};
  S.Cam.LookAt = {0, 0, 0};
  S.Cam.Up = {0, 0, -1};
  S.Cam.Width = 33;
  S.Cam.Height = 21;
  S.Objects.push_back(object("floor", SceneObject::Shape::Plane,
                             translateScale({0, 0, 0}, 100)));
  Result<GBuffer> G = renderGBuffer(S);
  ASSERT_TRUE(bool(G)) << G.message();
  TestCamera Cam(S.Cam, 33, 21);
  for (int J = 0; J < 21; ++J)
    for (int I = 0; I < 33; ++I) {
      size_t P = size_t(J) * 33 + I;
      ASSERT_EQ(G->ObjectId[P], 1u);
      // Looking straight down: z_cam is the height everywhere.
      EXPECT_FLOAT_EQ(G->Depth[P], 1.0f / 3);
      EXPECT_NEAR(G->NormalX[P], 0, 1e-7);
      EXPECT_EQ(G->NormalY[P], 1.0f);
      EXPECT_NEAR(G->NormalZ[P], 0, 1e-7);
    }
  EXPECT_EQ(G->Depth[10 * 33 + 16], float(1.0 / 3.0));
}

TEST(GeometricRendererTest, PlaneSeenFromBelowFacesTheEye) {
  Scene S;
  S.Cam.Eye = {0, -2, 0.5};
  S.Cam.LookAt = {0, 0, 0.5};
  S.Cam.Up = {0, 0, 1};
  S.Cam.Width = 9;
  S.Cam.Height = 9;
  S.Objects.push_back(
      object("floor", SceneObject::Shape::Plane, identityMatrix()));
  Result<GBuffer> G = renderGBuffer(S);
  ASSERT_TRUE(bool(G)) << G.message();
  size_t P = 4 * 9 + 4;
  ASSERT_EQ(G->ObjectId[P], 1u);
  EXPECT_EQ(G->NormalY[P], -1.0f);
  EXPECT_EQ(G->Depth[P], 0.5f);
}

TEST(GeometricRendererTest, PlaneIsClippedToTheQuad) {
  Scene S;
  S.Cam.Eye = {0, 4, 0};
  S.Cam.LookAt = {0, 0, 0};
  S.Cam.Up = {0, 0, -1};
  S.Cam.FovY = 90;
  S.Cam.Width = 40;
  S.Cam.Height = 40;
  S.Objects.push_back(
      object("quad", SceneObject::Shape::Plane, identityMatrix()));
  Result<GBuffer> G = renderGBuffer(S);
  ASSERT_TRUE(bool(G)) << G.message();
  // The quad spans [-1, 1] at distance 4 under a 90 degree field: the
  // central quarter of the image in each direction, 10 of 40 pixels.
  EXPECT_EQ(gatherPixels(*G, 1).size(), 10u * 10u);
  EXPECT_EQ(G->ObjectId[20 * 40 + 20], 1u);
  EXPECT_EQ(G->ObjectId[20 * 40 + 14], 0u);
}

TEST(GeometricRendererTest, BoxFaceAndRotatedBoxNormals) {
  Scene S = sphereScene(51, 51);
  S.Objects[0].Kind = SceneObject::Shape::Box;
  S.Objects[0].Transform = translateScale({0, 0, 0}, 0.5);
  Result<GBuffer> G = renderGBuffer(S);
  ASSERT_TRUE(bool(G)) << G.message();
  size_t P = 25 * 51 + 25;
  ASSERT_EQ(G->ObjectId[P], 1u);
  EXPECT_EQ(G->Depth[P], float(1 / 4.5));
  EXPECT_EQ(G->NormalZ[P], 1.0f);

  // Rotated 45 degrees about y: the centre ray meets the vertical edge; a
  // pixel to the right sees the face whose normal is (1, 0, 1)/sqrt 2.
  const double C = std::sqrt(0.5);
  S.Objects[0].Transform = {0.5 * C,  0, 0.5 * C, 0, 0, 0.5, 0, 0,
                            -0.5 * C, 0, 0.5 * C, 0, 0, 0,   0, 1};
  G = renderGBuffer(S);
  ASSERT_TRUE(bool(G)) << G.message();
  P = 25 * 51 + 30;
  ASSERT_EQ(G->ObjectId[P], 1u);
  EXPECT_NEAR(G->NormalX[P], C, 1e-6);
  EXPECT_NEAR(G->NormalY[P], 0, 1e-6);
  EXPECT_NEAR(G->NormalZ[P], C, 1e-6);
}

TEST(GeometricRendererTest, EyeInsideSphereSeesTheInsideFacingIt) {
  Scene S = sphereScene(21, 21);
  S.Objects[0].Transform = translateScale({0, 0, 5}, 3);
  Result<GBuffer> G = renderGBuffer(S);
  ASSERT_TRUE(bool(G)) << G.message();
  size_t P = 10 * 21 + 10;
  ASSERT_EQ(G->ObjectId[P], 1u);
  EXPECT_EQ(G->Depth[P], float(1 / 3.0));
  EXPECT_EQ(G->NormalZ[P], 1.0f) << "the inside normal, facing the eye";
}

TEST(GeometricRendererTest, OcclusionPicksTheNearest) {
  Scene S = sphereScene(41, 41);
  S.Objects.push_back(object("front", SceneObject::Shape::Sphere,
                             translateScale({0, 0, 2}, 0.5)));
  Result<GBuffer> G = renderGBuffer(S);
  ASSERT_TRUE(bool(G)) << G.message();
  size_t P = 20 * 41 + 20;
  EXPECT_EQ(G->ObjectId[P], 2u);
  EXPECT_EQ(G->Depth[P], float(1 / 2.5));
  EXPECT_EQ(G->Objects.size(), 2u);
  EXPECT_EQ(G->Objects[1].Name, "front");
}

TEST(GeometricRendererTest, MeshCubeMatchesAnalyticBox) {
  TriangleMesh Cube;
  for (int K = 0; K < 8; ++K) {
    Cube.Positions.push_back(K & 1 ? 1.f : -1.f);
    Cube.Positions.push_back(K & 2 ? 1.f : -1.f);
    Cube.Positions.push_back(K & 4 ? 1.f : -1.f);
  }
  Cube.Triangles = {0, 2, 3, 0, 3, 1, 4, 5, 7, 4, 7, 6, 0, 1, 5, 0, 5, 4,
                    2, 6, 7, 2, 7, 3, 0, 4, 6, 0, 6, 2, 1, 3, 7, 1, 7, 5};
  Scene S = sphereScene(64, 48);
  S.Cam.Eye = {2.5, 3, 6};
  const double C = std::cos(0.3), Sn = std::sin(0.3);
  Mat4 M = {0.8 * C,   0, 0.8 * Sn, 0.1, 0, 0.8, 0, 0,
            -0.8 * Sn, 0, 0.8 * C,  0,   0, 0,   0, 1};
  S.Objects[0].Kind = SceneObject::Shape::Box;
  S.Objects[0].Transform = M;
  Scene SM = S;
  SM.Objects[0].Kind = SceneObject::Shape::Mesh;
  SM.Objects[0].Mesh = Cube;
  Result<GBuffer> A = renderGBuffer(S), B = renderGBuffer(SM);
  ASSERT_TRUE(bool(A)) << A.message();
  ASSERT_TRUE(bool(B)) << B.message();
  size_t Hits = 0;
  for (size_t P = 0; P < A->pixelCount(); ++P) {
    ASSERT_EQ(A->ObjectId[P], B->ObjectId[P]) << "pixel " << P;
    if (!A->ObjectId[P])
      continue;
    ++Hits;
    EXPECT_NEAR(A->Depth[P], B->Depth[P], 1e-6 * A->Depth[P]);
    EXPECT_NEAR(A->NormalX[P], B->NormalX[P], 1e-5);
    EXPECT_NEAR(A->NormalY[P], B->NormalY[P], 1e-5);
    EXPECT_NEAR(A->NormalZ[P], B->NormalZ[P], 1e-5);
  }
  EXPECT_GT(Hits, 300u);
}

TEST(GeometricRendererTest, MeshNormalsInterpolate) {
  // A square facing +z whose vertex normals lean outwards; at the centre the
  // blend is +z, halfway to the right it leans right.
  TriangleMesh Q;
  Q.Positions = {-1, -1, 0, 1, -1, 0, 1, 1, 0, -1, 1, 0};
  const float L = 0.6f, Z = 0.8f;
  Q.Normals = {-L, 0, Z, L, 0, Z, L, 0, Z, -L, 0, Z};
  Q.Triangles = {0, 1, 2, 0, 2, 3};
  Scene S = sphereScene(41, 41);
  S.Cam.FovY = 30;
  S.Objects[0].Kind = SceneObject::Shape::Mesh;
  S.Objects[0].Mesh = Q;
  S.Objects[0].Transform = translateScale({0, 0, 0}, 1);
  Result<GBuffer> G = renderGBuffer(S);
  ASSERT_TRUE(bool(G)) << G.message();
  size_t Centre = 20 * 41 + 20;
  ASSERT_EQ(G->ObjectId[Centre], 1u);
  EXPECT_NEAR(G->NormalX[Centre], 0, 1e-6);
  EXPECT_NEAR(G->NormalZ[Centre], 1, 1e-6);
  EXPECT_EQ(G->Depth[Centre], 0.2f);
  TestCamera Cam(S.Cam, 41, 41);
  // Pixel 30's hit x = 5 * dir.x; the blend of normals is linear in x.
  double X = Cam.point(30, 20, 5).X;
  double Nx = L * X, Nz = Z;
  double Len = std::sqrt(Nx * Nx + Nz * Nz);
  size_t P = 20 * 41 + 30;
  ASSERT_EQ(G->ObjectId[P], 1u);
  EXPECT_NEAR(G->NormalX[P], Nx / Len, 1e-6);
  EXPECT_NEAR(G->NormalZ[P], Nz / Len, 1e-6);
  // Without normals: the face normal.
  S.Objects[0].Mesh.Normals.clear();
  G = renderGBuffer(S);
  ASSERT_TRUE(bool(G)) << G.message();
  EXPECT_EQ(G->NormalX[P], 0.0f);
  EXPECT_EQ(G->NormalZ[P], 1.0f);
}

TEST(GeometricRendererTest, ObjectGeometryMatrices) {
  Scene S = sphereScene(16, 12);
  S.Objects[0].Transform = translateScale({1, 2, 3}, 2);
  S.Objects[0].ShadeTransform = translateScale({0, 0, 0}, 0.5);
  Result<GBuffer> G = renderGBuffer(S);
  ASSERT_TRUE(bool(G)) << G.message();
  ASSERT_EQ(G->Objects.size(), 1u);
  const ObjectGeometry &O = G->Objects[0];
  EXPECT_EQ(O.Name, "ball");
  EXPECT_EQ(O.EyePosition.Z, 5);
  Mat4 ModelInverse = {0.5, 0, 0,   -0.5, 0, 0.5, 0, -1,
                       0,   0, 0.5, -1.5, 0, 0,   0, 1};
  EXPECT_EQ(O.ModelInverse, ModelInverse);
  Mat4 ShadeInverse = {1, 0, 0, -1, 0, 1, 0, -2, 0, 0, 1, -3, 0, 0, 0, 1};
  EXPECT_EQ(O.ShadeInverse, ShadeInverse);
  // view_inverse of (i, j, depth) at the camera distance 1 is eye + dir.
  TestCamera Cam(S.Cam, 16, 12);
  Vec3 P = transformPoint(O.ViewInverse, {3, 7, 1});
  Vec3 Q = Cam.point(3, 7, 1);
  EXPECT_NEAR(P.X, Q.X, 1e-15);
  EXPECT_NEAR(P.Y, Q.Y, 1e-15);
  EXPECT_NEAR(P.Z, Q.Z, 1e-15);
}

/// For every hit pixel: view_inverse reproduces the point on the exact pixel
/// ray at z_cam = 1 / double(float depth), to 1e-9 relative; for analytic
/// shapes, that point lies on the surface to float-depth accuracy.
void checkReconstruction(const Scene &S, const GBuffer &G) {
  TestCamera Cam(S.Cam, G.Width, G.Height);
  size_t Hits = 0;
  for (int J = 0; J < G.Height; ++J)
    for (int I = 0; I < G.Width; ++I) {
      size_t P = size_t(J) * G.Width + I;
      uint32_t Id = G.ObjectId[P];
      if (!Id)
        continue;
      ++Hits;
      ASSERT_LE(Id, G.Objects.size());
      const ObjectGeometry &O = G.Objects[Id - 1];
      double D = G.Depth[P];
      Vec3 World = transformPoint(O.ViewInverse, {double(I), double(J), D});
      Vec3 Expected = Cam.point(I, J, 1.0L / D);
      double Scale = distance(Expected, O.EyePosition);
      ASSERT_LT(distance(World, Expected), 1e-9 * Scale) << I << "," << J;
      // Unit normals facing the eye.
      ASSERT_NEAR(normalLength(G, P), 1.0f, 1e-6) << I << "," << J;
      Vec3 Dir = Cam.dir(I, J);
      double Facing =
          Dir.X * G.NormalX[P] + Dir.Y * G.NormalY[P] + Dir.Z * G.NormalZ[P];
      const SceneObject &Obj = S.Objects[Id - 1];
      if (Obj.Kind != SceneObject::Shape::Mesh)
        ASSERT_LE(Facing, 1e-6) << Obj.Name << " " << I << "," << J;
      Vec3 Local = transformPoint(O.ModelInverse, World);
      // float depth: about 6e-8 relative along the ray.
      double Tol = 2e-7 * Scale *
                   std::sqrt(O.ModelInverse[0] * O.ModelInverse[0] +
                             O.ModelInverse[1] * O.ModelInverse[1] +
                             O.ModelInverse[2] * O.ModelInverse[2]) *
                   4;
      switch (Obj.Kind) {
      case SceneObject::Shape::Sphere:
        ASSERT_NEAR(std::sqrt(Local.X * Local.X + Local.Y * Local.Y +
                              Local.Z * Local.Z),
                    1, Tol)
            << Obj.Name << " " << I << "," << J;
        break;
      case SceneObject::Shape::Plane:
        ASSERT_NEAR(Local.Y, 0, Tol) << Obj.Name;
        ASSERT_LE(std::fabs(Local.X), 1 + Tol);
        ASSERT_LE(std::fabs(Local.Z), 1 + Tol);
        break;
      case SceneObject::Shape::Box:
        ASSERT_NEAR(std::max({std::fabs(Local.X), std::fabs(Local.Y),
                              std::fabs(Local.Z)}),
                    1, Tol)
            << Obj.Name;
        break;
      default:
        break;
      }
    }
  EXPECT_GT(Hits, 0u);
}

TEST(GeometricRendererTest, ReconstructionOfTheDefaultScene) {
  Scene S = defaultScene();
  Result<GBuffer> G = renderGBuffer(S);
  ASSERT_TRUE(bool(G)) << G.message();
  checkReconstruction(S, *G);
}

TEST(GeometricRendererTest, ReconstructionOffAxisCamera) {
  Scene S = defaultScene();
  S.Cam.Eye = {-5.5, 1.3, 4.1};
  S.Cam.LookAt = {0.4, 0.6, -0.3};
  S.Cam.Up = {0.1, 1, 0.2};
  S.Cam.FovY = 55;
  Result<GBuffer> G = renderGBuffer(S, 97, 61);
  ASSERT_TRUE(bool(G)) << G.message();
  EXPECT_EQ(G->Width, 97);
  EXPECT_EQ(G->Height, 61);
  checkReconstruction(S, *G);
}

TEST(GeometricRendererTest, DefaultSceneComposition) {
  Scene S = defaultScene();
  Result<GBuffer> G = renderGBuffer(S);
  ASSERT_TRUE(bool(G)) << G.message();
  ASSERT_EQ(G->Width, 320);
  ASSERT_EQ(G->Height, 243);
  std::map<uint32_t, size_t> Count;
  for (uint32_t Id : G->ObjectId)
    ++Count[Id];
  EXPECT_EQ(Count[NoObject], 0u) << "the floor fills the background";
  for (uint32_t Id = 1; Id <= 5; ++Id)
    EXPECT_GT(Count[Id], 1000u) << S.Objects[Id - 1].Name << " is visible";
  for (uint32_t Id = 2; Id <= 5; ++Id)
    EXPECT_GT(Count[1], Count[Id]) << "the floor is the largest object";
  EXPECT_GT(Count[1], G->pixelCount() / 2);
  // No object touches the frame's edge except the floor: all are in view.
  for (int I = 0; I < 320; ++I) {
    EXPECT_EQ(G->ObjectId[I], 1u);
    EXPECT_EQ(G->ObjectId[242 * 320 + I], 1u);
  }
  for (int J = 0; J < 243; ++J) {
    EXPECT_EQ(G->ObjectId[J * 320], 1u);
    EXPECT_EQ(G->ObjectId[J * 320 + 319], 1u);
  }
}

TEST(GeometricRendererTest, AbsurdSizesAreRejectedUpFront) {
  Scene S = sphereScene(10, 10);
  Result<GBuffer> G = renderGBuffer(S, 1000000, 1000000);
  ASSERT_FALSE(bool(G));
  EXPECT_TRUE(
      mentions(G.diagnostics(), "1000000x1000000 pixels would need 44 TB"))
      << G.message();
  G = renderGBuffer(S, -5, 10);
  ASSERT_FALSE(bool(G));
  EXPECT_TRUE(mentions(G.diagnostics(), "must be positive")) << G.message();
  S.Cam.Width = 0;
  G = renderGBuffer(S);
  ASSERT_FALSE(bool(G));
}

TEST(GeometricRendererTest, RejectsBadScenesBuiltInCode) {
  Scene S = sphereScene(10, 10);
  S.Cam.LookAt = S.Cam.Eye;
  Result<GBuffer> G = renderGBuffer(S);
  ASSERT_FALSE(bool(G));
  EXPECT_TRUE(mentions(G.diagnostics(), "camera: eye and look_at coincide"));

  S = sphereScene(10, 10);
  S.Objects[0].Transform = Mat4{};
  G = renderGBuffer(S);
  ASSERT_FALSE(bool(G));
  EXPECT_TRUE(mentions(G.diagnostics(), "objects[0] 'ball'")) << G.message();

  S = sphereScene(10, 10);
  S.Objects[0].Kind = SceneObject::Shape::Mesh;
  S.Objects[0].Mesh.Positions = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  S.Objects[0].Mesh.Triangles = {0, 1, 3};
  G = renderGBuffer(S);
  ASSERT_FALSE(bool(G));
  EXPECT_TRUE(mentions(G.diagnostics(), "index 3 is out of range"))
      << G.message();

  S.Objects[0].Mesh.Triangles.clear();
  G = renderGBuffer(S);
  ASSERT_FALSE(bool(G));
  EXPECT_TRUE(mentions(G.diagnostics(), "no triangles")) << G.message();
}

TEST(GeometricRendererTest, EmptySceneRendersBackground) {
  Scene S = sphereScene(8, 6);
  S.Objects.clear();
  Result<GBuffer> G = renderGBuffer(S);
  ASSERT_TRUE(bool(G)) << G.message();
  EXPECT_EQ(G->ObjectId, Plane<uint32_t>(48, NoObject));
  EXPECT_TRUE(G->Objects.empty());
}

} // namespace
