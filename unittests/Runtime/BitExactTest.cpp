//===- BitExactTest.cpp - Loader then reader equals the original ----------===//
///
/// The invariant of docs/specialization.md on real pixels: for every shipped
/// shader, every single parameter and random parameter sets, the loader's
/// frame at values V0 and each reader update after it, in place, give the
/// original shader's colours at the same values, bit for bit, on every
/// pixel of the default scene and of the textured scene (whose textures
/// are real images, so the lookups the loader caches are real lookups).
///
//===----------------------------------------------------------------------===//

#include "shaderjit/Check.h"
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
  /// The images the scene binds, by handle.
  std::vector<double> Textures;
};

Fixture makeFixture(const Scene &Sc) {
  Fixture F;
  auto G = renderGBuffer(Sc);
  EXPECT_TRUE(G) << G.message();
  if (G)
    F.G = *G;
  auto O = prepareShading(Sc);
  EXPECT_TRUE(O) << O.message();
  if (O)
    F.Objects = *O;
  for (const ObjectShading &OS : F.Objects)
    for (size_t K = 0; K < OS.Params.size(); ++K)
      if (OS.Program->params()[K].Type == ParamInfo::Kind::Texture)
        F.Textures.push_back(OS.Params[K]);
  return F;
}

const std::vector<Fixture> &fixtures() {
  static std::vector<Fixture> Fs = [] {
    std::vector<Fixture> Fs;
    Fs.push_back(makeFixture(defaultScene()));
    auto Textured = loadScene(std::string(SHADERJIT_SOURCE_DIR) +
                              "/scenes/textured/textured.json");
    EXPECT_TRUE(Textured) << Textured.message();
    if (Textured)
      Fs.push_back(makeFixture(*Textured));
    return Fs;
  }();
  return Fs;
}

/// A value within the parameter's range (or near its default without one);
/// for a Texture, one of the scene's images or none.
double randomValue(const ParamInfo &P, const Fixture &F, std::mt19937 &Rng) {
  if (P.Type == ParamInfo::Kind::Texture) {
    size_t K = Rng() % (F.Textures.size() + 1);
    return K < F.Textures.size() ? F.Textures[K] : 0.0;
  }
  return P.at(std::uniform_real_distribution<double>(0, 1)(Rng));
}

/// Loader with V0, then the reader in place with three values V1, V2, V3
/// (differing from V0 on Set only), each frame against the original at the
/// same values, on every object of the two scenes using S.
void checkSet(const Shader &S, const std::vector<std::string> &Set,
              std::mt19937 &Rng) {
  SpecializeOptions Opts;
  Opts.Kernel.DoubleOutput = true;
  auto Spec = specialize(S, Set, Opts);
  ASSERT_TRUE(Spec) << Spec.message();
  EXPECT_FALSE((*Spec)->info().Unspecialized) << (*Spec)->info().Reason;
  auto Orig = compileOriginal(S, Opts.Kernel);
  ASSERT_TRUE(Orig) << Orig.message();
  std::string Name;
  for (const std::string &P : Set)
    Name += P + " ";
  size_t Checked = 0;
  for (const Fixture &F : fixtures())
    for (size_t Obj = 0; Obj < F.Objects.size(); ++Obj) {
      if (F.Objects[Obj].Program->irHash() != S.irHash())
        continue;
      ++Checked;
      PixelSpan Span = gatherPixels(F.G, uint32_t(Obj + 1));
      std::vector<double> V0 = F.Objects[Obj].Params;
      std::vector<std::vector<double>> Moves(3, V0);
      for (const std::string &P : Set) {
        int K = S.findParam(P);
        V0[K] = randomValue(S.params()[K], F, Rng);
        for (std::vector<double> &V : Moves)
          V[K] = randomValue(S.params()[K], F, Rng);
      }
      auto Check = checkSpecialization(**Spec, **Orig, Span, F.G.Objects[Obj],
                                       V0, Moves);
      ASSERT_TRUE(Check) << Check.message();
      EXPECT_EQ(Check->Loader.Differing, 0u)
          << S.name() << " on {" << Name << "} object " << Obj << ": loader";
      for (size_t M = 0; M < Moves.size(); ++M)
        EXPECT_EQ(Check->Readers[M].Differing, 0u)
            << S.name() << " on {" << Name << "} object " << Obj << ": move "
            << M;
    }
  EXPECT_GT(Checked, 0u) << S.name() << " shades no object of the scenes";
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

/// NaNs of both signs meet in one sum (0/0 at run time is x86's negative
/// default NaN, fabs of it the positive one); the first operand's NaN wins,
/// and the optimizer may order the operands differently in the original
/// and in the reader. Every NaN in the image is the canonical quiet NaN, so
/// the two agree (the fuzzer found this: regressions/008).
TEST(BitExactTest, NaNColoursAreTheCanonicalNaN) {
  auto S = Shader::compileSource(R"(
#pragma shaderjit param p default(0.5) range(0, 1)
void Nans(int i, int j, Vec eye_position, Vec surface_normal, Flt depth,
          Matrix view_inverse, Matrix model_inverse, Matrix shade_inverse,
          PImageStruct dib, double p) {
  Vec z = VecNormalize(VecSub(eye_position, eye_position));
  double sum = p + z.x * depth + fabs(z.y) + (double)i;
  SetPixelColor(j, i, vec(z.x, fabs(z.y), sum), dib);
}
)",
                                 "nans.c");
  ASSERT_TRUE(S) << S.message();
  auto G = renderGBuffer(defaultScene(), 64, 48);
  ASSERT_TRUE(G) << G.message();
  PixelSpan Span = gatherPixels(*G, 1);
  ASSERT_GT(Span.size(), 0u);
  for (bool Double : {false, true}) {
    SpecializeOptions Opts;
    Opts.Kernel.DoubleOutput = Double;
    auto Orig = compileOriginal(**S, Opts.Kernel);
    auto Spec = specialize(**S, {"p"}, Opts);
    ASSERT_TRUE(Orig && Spec);
    ColourPlanes Out;
    ASSERT_TRUE((*Orig)->run(Span, makeUniforms(G->Objects[0], {0.25}), Out));
    for (size_t I = 0; I < Span.size(); ++I) {
      if (Double) {
        for (const Plane<double> *C : {&Out.R, &Out.G, &Out.B}) {
          uint64_t Bits;
          std::memcpy(&Bits, &(*C)[I], 8);
          ASSERT_EQ(Bits, 0x7ff8000000000000u) << "pixel " << I;
        }
      } else {
        for (const Plane<float> *C : {&Out.Rf, &Out.Gf, &Out.Bf}) {
          uint32_t Bits;
          std::memcpy(&Bits, &(*C)[I], 4);
          ASSERT_EQ(Bits, 0x7fc00000u) << "pixel " << I;
        }
      }
    }
    auto Check = checkSpecialization(**Spec, **Orig, Span, G->Objects[0],
                                     {0.25}, {{0.75}, {0.5}});
    ASSERT_TRUE(Check) << Check.message();
    EXPECT_EQ(Check->Loader.Differing, 0u);
    for (const PlaneDifference &D : Check->Readers)
      EXPECT_EQ(D.Differing, 0u);
  }
}

} // namespace
