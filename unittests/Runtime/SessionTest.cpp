//===- SessionTest.cpp - The driver loop's semantics ----------------------===//

#include "RuntimeTestUtil.h"

using namespace shaderjit;
using namespace shaderjit::testutil;

namespace {

EngineOptions noDisk() {
  EngineOptions O;
  O.DiskCache = false;
  return O;
}

SessionOptions synchronous() {
  SessionOptions O;
  O.Asynchronous = false;
  return O;
}

/// The first Phong object of the small default scene.
size_t phongObject(const Session &S) {
  for (size_t K = 0; K < S.objects().size(); ++K)
    if (S.objects()[K].Program->name() == "Phong")
      return K;
  return 0;
}

TEST(SessionTest, SelectingASetRunsTheLoaderOnceThenTheReader) {
  Engine E(noDisk());
  Session S(E, smallScene().G, smallScene().Objects, synchronous());
  ASSERT_TRUE(S.renderAll());
  size_t Obj = phongObject(S);
  ASSERT_TRUE(S.selectObject(Obj));
  ASSERT_TRUE(S.selectParams({"ks"}));
  ASSERT_TRUE(S.setValue("ks", 0.9));
  EXPECT_TRUE(S.lastFrame().Specialized);
  EXPECT_TRUE(S.lastFrame().RanLoader);
  EXPECT_TRUE(matchesOriginal(S, Obj));
  ASSERT_TRUE(S.setValue("ks", 0.2));
  EXPECT_FALSE(S.lastFrame().RanLoader);
  EXPECT_TRUE(matchesOriginal(S, Obj));
}

TEST(SessionTest, TheFasterOfReaderAndOriginalShades) {
  Engine E(noDisk());
  Session S(E, smallScene().G, smallScene().Objects, synchronous());
  size_t Obj = phongObject(S);
  ASSERT_TRUE(S.selectObject(Obj));
  ASSERT_TRUE(S.selectParams({"ks"}));
  // The loader, then the reader and the original taking turns (reader,
  // original, original, reader), then the faster of the two on every
  // update.
  std::vector<FrameSource> Want = {FrameSource::Loader, FrameSource::Reader,
                                   FrameSource::Measuring,
                                   FrameSource::Measuring, FrameSource::Reader};
  for (int K = 0; K < 8; ++K) {
    ASSERT_TRUE(S.setValue("ks", 0.1 * (K + 1)));
    const FrameStats &F = S.lastFrame();
    EXPECT_TRUE(matchesOriginal(S, Obj)) << K;
    if (K < int(Want.size())) {
      EXPECT_EQ(F.Source, Want[K]) << K;
      EXPECT_FALSE(F.Chosen) << K;
      continue;
    }
    EXPECT_TRUE(F.Chosen);
    EXPECT_GT(F.ReaderSeconds, 0);
    EXPECT_GT(F.OriginalSeconds, 0);
    EXPECT_EQ(F.Source, F.OriginalSeconds < F.ReaderSeconds
                            ? FrameSource::OriginalFaster
                            : FrameSource::Reader);
  }
  // A new selection measures again.
  ASSERT_TRUE(S.selectParams({"kd"}));
  ASSERT_TRUE(S.setValue("kd", 0.3));
  EXPECT_EQ(S.lastFrame().Source, FrameSource::Loader);
  ASSERT_TRUE(S.setValue("kd", 0.4));
  EXPECT_EQ(S.lastFrame().Source, FrameSource::Reader);
  EXPECT_FALSE(S.lastFrame().Chosen);
}

TEST(SessionTest, SwitchingTheSetReloadsTheCache) {
  Engine E(noDisk());
  Session S(E, smallScene().G, smallScene().Objects, synchronous());
  size_t Obj = phongObject(S);
  ASSERT_TRUE(S.selectObject(Obj));
  ASSERT_TRUE(S.selectParams({"ks"}));
  ASSERT_TRUE(S.setValue("ks", 0.9));
  ASSERT_TRUE(S.selectParams({"kd"}));
  ASSERT_TRUE(S.setValue("kd", 0.1));
  EXPECT_TRUE(S.lastFrame().RanLoader);
  EXPECT_TRUE(matchesOriginal(S, Obj));
  EXPECT_EQ(S.selectedParams(), std::vector<std::string>{"kd"});
}

TEST(SessionTest, AChangeOutsideTheSetRerunsTheLoader) {
  Engine E(noDisk());
  Session S(E, smallScene().G, smallScene().Objects, synchronous());
  size_t Obj = phongObject(S);
  ASSERT_TRUE(S.selectObject(Obj));
  ASSERT_TRUE(S.selectParams({"specular"}));
  ASSERT_TRUE(S.setValue("specular", 50));
  ASSERT_TRUE(S.setValue("kd", 0.05)); // cached kd*diffuse + ambient changes
  EXPECT_TRUE(S.lastFrame().RanLoader);
  EXPECT_TRUE(matchesOriginal(S, Obj));
  ASSERT_TRUE(S.setValue("specular", 5));
  EXPECT_FALSE(S.lastFrame().RanLoader);
  EXPECT_TRUE(matchesOriginal(S, Obj));
}

TEST(SessionTest, SeveralObjectsKeepTheirImages) {
  Engine E(noDisk());
  Session S(E, smallScene().G, smallScene().Objects, synchronous());
  ASSERT_TRUE(S.renderAll());
  std::vector<size_t> Phongs;
  for (size_t K = 0; K < S.objects().size(); ++K)
    if (S.objects()[K].Program->name() == "Phong")
      Phongs.push_back(K);
  ASSERT_GE(Phongs.size(), 2u);
  ASSERT_TRUE(S.selectObject(Phongs[0]));
  ASSERT_TRUE(S.selectParams({"red"}));
  ASSERT_TRUE(S.setValue("red", 0.05));
  ASSERT_TRUE(S.selectObject(Phongs[1]));
  ASSERT_TRUE(S.selectParams({"blue"}));
  ASSERT_TRUE(S.setValue("blue", 0.95));
  EXPECT_TRUE(matchesOriginal(S, Phongs[0]));
  EXPECT_TRUE(matchesOriginal(S, Phongs[1]));
  EXPECT_EQ(S.objects()[Phongs[0]].Params[0], 0.05);
  EXPECT_TRUE(S.resetValues());
  EXPECT_EQ(S.objects()[Phongs[1]].Params,
            smallScene().Objects[Phongs[1]].Params);
}

TEST(SessionTest, AnObjectWithNoPixels) {
  // A sphere behind the camera is in the scene but covers no pixel.
  Scene Sc = defaultScene();
  SceneObject Hidden = Sc.Objects.back();
  Hidden.Name = "hidden";
  Hidden.Kind = SceneObject::Shape::Sphere;
  Hidden.Shader = "phong";
  Hidden.Params.clear();
  Hidden.Transform = identityMatrix();
  Vec3 Behind = {2 * Sc.Cam.Eye.X - Sc.Cam.LookAt.X,
                 2 * Sc.Cam.Eye.Y - Sc.Cam.LookAt.Y,
                 2 * Sc.Cam.Eye.Z - Sc.Cam.LookAt.Z};
  Hidden.Transform[3] = Behind.X;
  Hidden.Transform[7] = Behind.Y;
  Hidden.Transform[11] = Behind.Z;
  Sc.Objects.push_back(Hidden);
  auto G = renderGBuffer(Sc, 64, 48);
  ASSERT_TRUE(G) << G.message();
  auto O = prepareShading(Sc);
  ASSERT_TRUE(O) << O.message();
  Engine E(noDisk());
  Session S(E, *G, *O, synchronous());
  ASSERT_TRUE(S.renderAll());
  ASSERT_TRUE(S.selectObject("hidden"));
  ASSERT_TRUE(S.selectParams({"ks"}));
  ASSERT_TRUE(S.setValue("ks", 0.3));
  EXPECT_EQ(S.lastFrame().Pixels, 0u);
  EXPECT_TRUE(S.lastFrame().Specialized);
}

TEST(SessionTest, UnspecializedShaderServesWhileCompiling) {
  Engine E(noDisk());
  Session S(E, smallScene().G, smallScene().Objects); // asynchronous
  size_t Obj = phongObject(S);
  ASSERT_TRUE(S.selectObject(Obj));
  ASSERT_TRUE(S.selectParams({"lx", "ly"}));
  // Whatever served this frame, it is the right image.
  ASSERT_TRUE(S.setValue("lx", 3));
  EXPECT_TRUE(matchesOriginal(S, Obj));
  ASSERT_TRUE(S.waitForSpecialization());
  ASSERT_TRUE(S.setValue("ly", -3));
  EXPECT_TRUE(S.lastFrame().Specialized);
  EXPECT_TRUE(matchesOriginal(S, Obj));
}

TEST(SessionTest, BadRequestsAreDiagnostics) {
  Engine E(noDisk());
  Session S(E, smallScene().G, smallScene().Objects, synchronous());
  EXPECT_FALSE(S.selectObject(99));
  EXPECT_FALSE(S.selectObject("no such object"));
  ASSERT_TRUE(S.selectObject(phongObject(S)));
  EXPECT_FALSE(S.selectParams({"nope"}));
  EXPECT_FALSE(S.selectParams({}));
  EXPECT_FALSE(S.setValue("nope", 1));
  EXPECT_FALSE(S.setValue("ks", std::nan("")));
  EXPECT_EQ(S.objectAt(-1, 0), -1);
}

TEST(SessionTest, ObjectAtMatchesTheGBuffer) {
  Engine E(noDisk());
  Session S(E, smallScene().G, smallScene().Objects, synchronous());
  const GBuffer &G = smallScene().G;
  for (int J = 0; J < G.Height; J += 7)
    for (int I = 0; I < G.Width; I += 5) {
      uint32_t Id = G.ObjectId[size_t(J) * G.Width + I];
      EXPECT_EQ(S.objectAt(I, J), Id == NoObject ? -1 : int(Id) - 1);
    }
}

} // namespace
