//===- RuntimeTestUtil.h - Shared helpers of the runtime tests ------------===//
#ifndef SHADERJIT_UNITTESTS_RUNTIMETESTUTIL_H
#define SHADERJIT_UNITTESTS_RUNTIMETESTUTIL_H

#include "shaderjit/Engine.h"
#include "shaderjit/Scene.h"
#include "shaderjit/Session.h"

#include "gtest/gtest.h"

#include <cstring>
#include <filesystem>
#include <random>
#include <unistd.h>

namespace shaderjit {
namespace testutil {

inline std::shared_ptr<const Shader> phong() {
  auto S = Shader::compileSource(*Shader::shippedSource("phong"), "phong.c");
  EXPECT_TRUE(S) << S.message();
  return *S;
}

/// A fresh, empty folder for one test.
inline std::string freshDir(const std::string &Name) {
  static int Counter = 0;
  auto P = std::filesystem::temp_directory_path() /
           ("sj-" + Name + "-" + std::to_string(::getpid()) + "-" +
            std::to_string(Counter++));
  std::filesystem::remove_all(P);
  std::filesystem::create_directories(P);
  return P.string();
}

/// The default scene at a small size, with its shading.
struct SmallScene {
  GBuffer G;
  std::vector<ObjectShading> Objects;
};

inline const SmallScene &smallScene() {
  static SmallScene S = [] {
    SmallScene S;
    auto G = renderGBuffer(defaultScene(), 96, 72);
    EXPECT_TRUE(G) << G.message();
    S.G = *G;
    auto O = prepareShading(defaultScene());
    EXPECT_TRUE(O) << O.message();
    S.Objects = *O;
    return S;
  }();
  return S;
}

/// Does Img hold, on object Obj's pixels, exactly what the unspecialized
/// shader gives with the object's current values in Sess?
inline ::testing::AssertionResult matchesOriginal(const Session &Sess,
                                                  size_t Obj) {
  const ObjectShading &O = Sess.objects()[Obj];
  auto K = compileOriginal(*O.Program);
  if (!K)
    return ::testing::AssertionFailure() << K.message();
  PixelSpan Span = gatherPixels(Sess.gbuffer(), uint32_t(Obj + 1));
  ColourPlanes C;
  (*K)->run(Span, makeUniforms(Sess.gbuffer().Objects[Obj], O.Params), C);
  for (size_t I = 0; I < Span.size(); ++I) {
    const float *Px = &Sess.image().RGB[size_t(Span.PixelIndex[I]) * 3];
    if (std::memcmp(&Px[0], &C.Rf[I], 4) || std::memcmp(&Px[1], &C.Gf[I], 4) ||
        std::memcmp(&Px[2], &C.Bf[I], 4))
      return ::testing::AssertionFailure()
             << "pixel " << I << " of object " << Obj << " differs";
  }
  return ::testing::AssertionSuccess();
}

} // namespace testutil
} // namespace shaderjit

#endif
