//===- ReaderContractTest.cpp - The loader's frame, the reader's channels -===//
///
/// The contract of Specialization (shaderjit/Engine.h): the loader shades
/// the whole frame; the reader updates in place only the channels that
/// depend on its parameter set, and refuses planes that are not those of
/// its cache's latest loader run.
///
//===----------------------------------------------------------------------===//

#include "RuntimeTestUtil.h"

#include "shaderjit/Check.h"

#include <cmath>

using namespace shaderjit;
using namespace shaderjit::testutil;

namespace {

struct Fixture {
  PixelSpan Span = gatherPixels(smallScene().G, 2); // a Phong sphere
  const ObjectGeometry &Geo = smallScene().G.Objects[1];
  std::vector<double> Values = phong()->defaultValues();
  std::vector<double> uniforms() const { return makeUniforms(Geo, Values); }
};

TEST(ReaderContractTest, ColourParametersWriteOneChannel) {
  auto S = phong();
  for (auto [Param, Mask] : {std::pair<const char *, unsigned>{"red", 0b001},
                             {"green", 0b010},
                             {"blue", 0b100}}) {
    auto Sp = specialize(*S, {Param});
    ASSERT_TRUE(Sp) << Sp.message();
    EXPECT_EQ((*Sp)->info().ReaderChannels, Mask) << Param;
    EXPECT_EQ((*Sp)->info().readerChannelCount(), 1u);
    EXPECT_LE((*Sp)->info().BytesPerPixel, 8u) << Param;
  }
  auto Ks = specialize(*S, {"ks"});
  ASSERT_TRUE(Ks);
  EXPECT_EQ((*Ks)->info().ReaderChannels, 0b111u);
}

TEST(ReaderContractTest, TextureColourParameterCachesAtMost32Bytes) {
  auto T =
      Shader::compileSource(*Shader::shippedSource("texture"), "texture.c");
  ASSERT_TRUE(T) << T.message();
  auto Sp = specialize(**T, {"red0"});
  ASSERT_TRUE(Sp) << Sp.message();
  EXPECT_EQ((*Sp)->info().ReaderChannels, 0b001u);
  EXPECT_LE((*Sp)->info().BytesPerPixel, 32u);
}

TEST(ReaderContractTest, TheReaderLeavesTheOtherChannelsAlone) {
  Fixture F;
  auto Sp = specialize(*phong(), {"red"});
  ASSERT_TRUE(Sp);
  CacheBuffer Cache = (*Sp)->allocateCache(F.Span.size());
  ColourPlanes Out;
  ASSERT_TRUE((*Sp)->runLoader(F.Span, F.uniforms(), Cache, Out));
  // Mark green and blue: a reader that wrote them would overwrite the NaNs.
  for (float &G : Out.Gf)
    G = NAN;
  for (float &B : Out.Bf)
    B = NAN;
  F.Values[phong()->findParam("red")] = 0.25;
  ASSERT_TRUE((*Sp)->runReader(F.Span, F.uniforms(), Cache, Out));
  for (size_t K = 0; K < F.Span.size(); ++K) {
    ASSERT_TRUE(std::isnan(Out.Gf[K]) && std::isnan(Out.Bf[K])) << K;
    ASSERT_FALSE(std::isnan(Out.Rf[K])) << K;
  }
}

TEST(ReaderContractTest, TheLoadersFrameIsTheOriginals) {
  Fixture F;
  KernelConfig Exact;
  auto Orig = compileOriginal(*phong(), Exact);
  ASSERT_TRUE(Orig);
  for (const char *P : {"red", "specular", "lx"}) {
    auto Sp = specialize(*phong(), {P});
    ASSERT_TRUE(Sp);
    auto Check = checkSpecialization(**Sp, **Orig, F.Span, F.Geo, F.Values, {});
    ASSERT_TRUE(Check) << Check.message();
    EXPECT_TRUE(Check->Loader.exact()) << P;
    EXPECT_EQ(Check->Loader.Pixels, F.Span.size());
  }
}

TEST(ReaderContractTest, MisuseIsRefused) {
  Fixture F;
  auto Sp = specialize(*phong(), {"red"});
  ASSERT_TRUE(Sp);
  CacheBuffer Cache = (*Sp)->allocateCache(F.Span.size());
  ColourPlanes Out, Other;
  auto U = F.uniforms();
  // No loader has filled the cache.
  Status St = (*Sp)->runReader(F.Span, U, Cache, Out);
  ASSERT_FALSE(St);
  EXPECT_NE(St.message().find("filled by the loader"), std::string::npos)
      << St.message();
  ASSERT_TRUE((*Sp)->runLoader(F.Span, U, Cache, Out));
  EXPECT_TRUE((*Sp)->runReader(F.Span, U, Cache, Out));
  // Planes the loader did not write, of the right size or not.
  EXPECT_FALSE((*Sp)->runReader(F.Span, U, Cache, Other));
  Other = Out;
  Other.LoaderRun = 0;
  EXPECT_FALSE((*Sp)->runReader(F.Span, U, Cache, Other));
  // Planes of an earlier loader run: their other channels may be stale.
  ColourPlanes Earlier = Out;
  ASSERT_TRUE((*Sp)->runLoader(F.Span, U, Cache, Out));
  St = (*Sp)->runReader(F.Span, U, Cache, Earlier);
  ASSERT_FALSE(St);
  EXPECT_NE(St.message().find("latest loader run"), std::string::npos)
      << St.message();
  EXPECT_TRUE((*Sp)->runReader(F.Span, U, Cache, Out));
}

TEST(ReaderContractTest, ComparePlanesCountsBitsAndUlps) {
  ColourPlanes A, B;
  A.resize(3, /*Double=*/true);
  B.resize(3, /*Double=*/true);
  A.R = {1.0, 2.0, NAN};
  B.R = {1.0, std::nextafter(2.0, 3.0), NAN};
  A.G = B.G = {0.0, 0.0, 0.0};
  B.G[0] = -0.0;
  A.B = B.B = {5, 6, 7};
  PlaneDifference D = comparePlanes(A, B);
  EXPECT_EQ(D.Pixels, 3u);
  EXPECT_EQ(D.Differing, 2u); // -0 is not +0 bit for bit
  EXPECT_EQ(D.First, 0u);
  EXPECT_EQ(D.MaxUlpError, 1.0);
  EXPECT_EQ(D.MaxAbsError, std::nextafter(2.0, 3.0) - 2.0);
  EXPECT_FALSE(D.NaNOnly);
  B.B[2] = NAN;
  EXPECT_TRUE(std::isinf(comparePlanes(A, B).MaxAbsError));
}

} // namespace

namespace {

TEST(ReassociationTest, PhongAmbientCachesOneValueWithinAFewUlps) {
  Fixture F;
  KernelConfig Config;
  Config.DoubleOutput = true;
  auto Orig = compileOriginal(*phong(), Config);
  ASSERT_TRUE(Orig);
  std::vector<double> Moved = F.Values;
  Moved[phong()->findParam("ambient")] = 0.6;
  for (bool Reassociate : {false, true}) {
    SpecializeOptions Opts;
    Opts.Kernel = Config;
    Opts.Kernel.Reassociate = Reassociate;
    auto Sp = specialize(*phong(), {"ambient"}, Opts);
    ASSERT_TRUE(Sp);
    EXPECT_EQ((*Sp)->info().BytesPerPixel, Reassociate ? 8u : 16u);
    auto Check =
        checkSpecialization(**Sp, **Orig, F.Span, F.Geo, F.Values, {Moved});
    ASSERT_TRUE(Check) << Check.message();
    PlaneDifference D = Check->total();
    if (!Reassociate) {
      EXPECT_TRUE(D.exact());
      continue;
    }
    EXPECT_LE(D.MaxUlpError, 16);
    EXPECT_LT(D.MaxAbsError, 1e-14);
  }
  // Reassociated and exact specializations are different cache entries.
  KernelConfig R = Config;
  R.Reassociate = true;
  EXPECT_NE(Engine::cacheKey(*phong(), {"ambient"}, Config),
            Engine::cacheKey(*phong(), {"ambient"}, R));
}

} // namespace
