//===- BitExactTest.cpp - Loader then reader equals the original ----------===//
///
/// The invariant of docs/specialization.md on real pixels: for every shipped
/// shader, every single parameter and random parameter sets, the loader run
/// with values V0 and the reader with values V1 give the original shader's
/// colours with V1, bit for bit, on every pixel of the default scene.
///
//===----------------------------------------------------------------------===//

#include "shaderjit/Engine.h"
#include "shaderjit/Scene.h"
#include "shaderjit/Session.h"
#include "shaderjit/Shader.h"

#include "gtest/gtest.h"

#include <cstring>
#include <random>

using namespace shaderjit;

namespace {

struct Fixture {
  GBuffer G;
  std::vector<ObjectShading> Objects;
};

const Fixture &defaultFixture() {
  static Fixture F = [] {
    Fixture F;
    auto G = renderGBuffer(defaultScene());
    EXPECT_TRUE(G) << G.message();
    F.G = *G;
    auto O = prepareShading(defaultScene());
    EXPECT_TRUE(O) << O.message();
    F.Objects = *O;
    return F;
  }();
  return F;
}

/// A value within the parameter's range (or near its default without one).
double randomValue(const ParamInfo &P, std::mt19937 &Rng) {
  double Lo = P.HasRange ? P.Min : P.Default - 1;
  double Hi = P.HasRange ? P.Max : P.Default + 1;
  double V = std::uniform_real_distribution<double>(Lo, Hi)(Rng);
  return P.Type == ParamInfo::Kind::Int ? std::round(V) : V;
}

size_t countMismatches(const ColourPlanes &A, const ColourPlanes &B) {
  size_t N = 0;
  for (size_t K = 0; K < A.R.size(); ++K)
    N += std::memcmp(&A.R[K], &B.R[K], 8) || std::memcmp(&A.G[K], &B.G[K], 8) ||
         std::memcmp(&A.B[K], &B.B[K], 8);
  return N;
}

/// Loader with V0, reader with V1 (differing on Set only), against the
/// original with V1, on every object of the default scene using S.
void checkSet(const Shader &S, const std::vector<std::string> &Set,
              std::mt19937 &Rng) {
  const Fixture &F = defaultFixture();
  SpecializeOptions Opts;
  Opts.Kernel.DoubleOutput = true;
  auto Spec = specialize(S, Set, Opts);
  ASSERT_TRUE(Spec) << Spec.message();
  EXPECT_FALSE((*Spec)->info().Unspecialized) << (*Spec)->info().Reason;
  KernelConfig KC;
  KC.DoubleOutput = true;
  auto Orig = compileOriginal(S, KC);
  ASSERT_TRUE(Orig) << Orig.message();
  for (size_t Obj = 0; Obj < F.Objects.size(); ++Obj) {
    if (F.Objects[Obj].Program->irHash() != S.irHash())
      continue;
    PixelSpan Span = gatherPixels(F.G, uint32_t(Obj + 1));
    std::vector<double> V0 = F.Objects[Obj].Params, V1 = V0;
    for (const std::string &P : Set) {
      int K = S.findParam(P);
      V0[K] = randomValue(S.params()[K], Rng);
      V1[K] = randomValue(S.params()[K], Rng);
    }
    CacheBuffer Cache = (*Spec)->allocateCache(Span.size());
    (*Spec)->runLoader(Span, makeUniforms(F.G.Objects[Obj], V0), Cache);
    for (int Move = 0; Move < 3; ++Move) {
      ColourPlanes Got, Want;
      (*Spec)->runReader(Span, makeUniforms(F.G.Objects[Obj], V1), Cache, Got);
      (*Orig)->run(Span, makeUniforms(F.G.Objects[Obj], V1), Want);
      std::string Name;
      for (const std::string &P : Set)
        Name += P + " ";
      ASSERT_EQ(countMismatches(Got, Want), 0u)
          << S.name() << " on {" << Name << "} object " << Obj;
      for (const std::string &P : Set) {
        int K = S.findParam(P);
        V1[K] = randomValue(S.params()[K], Rng);
      }
    }
  }
}

std::vector<std::shared_ptr<const Shader>> shippedShaders() {
  std::vector<std::shared_ptr<const Shader>> Out;
  for (const std::string &N : Shader::shippedNames()) {
    auto S = Shader::compileSource(*Shader::shippedSource(N), N + ".c");
    EXPECT_TRUE(S) << S.message();
    if (S)
      Out.push_back(*S);
  }
  return Out;
}

TEST(BitExactTest, EverySingleParameterOfEveryShippedShader) {
  std::mt19937 Rng(1);
  for (const auto &S : shippedShaders())
    for (const ParamInfo &P : S->params())
      checkSet(*S, {P.Name}, Rng);
}

TEST(BitExactTest, RandomParameterSets) {
  std::mt19937 Rng(2);
  for (const auto &S : shippedShaders()) {
    for (int Trial = 0; Trial < 20; ++Trial) {
      std::vector<std::string> Set;
      for (const ParamInfo &P : S->params())
        if (Rng() % 3 == 0)
          Set.push_back(P.Name);
      if (Set.empty())
        Set.push_back(S->params()[Rng() % S->params().size()].Name);
      checkSet(*S, Set, Rng);
    }
  }
}

} // namespace
