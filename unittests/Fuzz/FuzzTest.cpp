//===- FuzzTest.cpp - The fuzzer's generator, check and reducer -----------===//
///
/// \file
/// Tests of shaderjit-fuzz's pieces (tools/shaderjit-fuzz): the generator is
/// deterministic, its shaders compile and use what the dialect offers
/// (texture lookups included, without changing the shaders that have
/// none), the fixture's images and surface coordinates, the differential
/// check passes on a shipped shader and on generated shaders that look up
/// textures and catches a wrong reader, cases survive a round trip through
/// the comment header, and the reducer finds small inputs without breaking
/// loop termination.
///
//===----------------------------------------------------------------------===//

#include "Differential.h"
#include "Reducer.h"
#include "ShaderGenerator.h"

#include "shaderjit/Engine.h"
#include "shaderjit/Shader.h"
#include "shaderjit/Texture.h"

#include "gtest/gtest.h"

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <set>

using namespace shaderjit;
using namespace shaderjit::fuzz;

namespace {

const Fixture &fixture() {
  static Fixture F = [] {
    auto R = makeFixture(32, 24);
    EXPECT_TRUE(R) << R.message();
    return R.take();
  }();
  return F;
}

TEST(ShaderGeneratorTest, SameSeedSameShader) {
  for (uint64_t Seed : {0ull, 1ull, 77ull, 123456789ull}) {
    GeneratedShader A = generateShader(Seed), B = generateShader(Seed);
    EXPECT_EQ(A.Source, B.Source);
    EXPECT_EQ(A.Name, B.Name);
  }
  EXPECT_NE(generateShader(1).Source, generateShader(2).Source);
}

/// How many of a generated shader's parameters are Textures.
unsigned textureParams(const GeneratedShader &G) {
  unsigned N = 0;
  for (const GeneratedParam &P : G.Params)
    N += P.IsTexture;
  return N;
}

TEST(ShaderGeneratorTest, ShadersCompileWithTheirParameters) {
  unsigned Textured = 0;
  for (uint64_t Seed = 1; Seed <= 60; ++Seed) {
    GeneratedShader G = generateShader(Seed);
    auto S = Shader::compileSource(G.Source, G.Name + ".c");
    ASSERT_TRUE(S) << "seed " << Seed << "\n" << S.message() << G.Source;
    EXPECT_EQ((*S)->name(), G.Name);
    const auto &Ps = (*S)->params();
    ASSERT_EQ(Ps.size(), G.Params.size());
    unsigned Textures = textureParams(G);
    Textured += Textures > 0;
    EXPECT_LE(Textures, 2u);
    EXPECT_GE(Ps.size() - Textures, 2u);
    EXPECT_LE(Ps.size() - Textures, 8u);
    for (size_t K = 0; K < Ps.size(); ++K) {
      EXPECT_EQ(Ps[K].Name, G.Params[K].Name);
      EXPECT_EQ(Ps[K].Type == ParamInfo::Kind::Texture, G.Params[K].IsTexture);
      if (G.Params[K].IsTexture) {
        // A Texture takes no pragma: the case binds its image.
        EXPECT_FALSE(Ps[K].HasRange || Ps[K].HasDefault);
        continue;
      }
      EXPECT_EQ(Ps[K].Type == ParamInfo::Kind::Int, G.Params[K].IsInt);
      EXPECT_TRUE(Ps[K].HasRange && Ps[K].HasDefault);
      EXPECT_EQ(Ps[K].Min, G.Params[K].Min);
      EXPECT_EQ(Ps[K].Max, G.Params[K].Max);
      EXPECT_EQ(Ps[K].Default, G.Params[K].Default);
    }
  }
  EXPECT_GT(Textured, 5u);
  EXPECT_LT(Textured, 40u);
}

TEST(ShaderGeneratorTest, TexturesLeaveTheOtherShadersAsTheyWere) {
  // Texture choices have their own random stream: a shader drawn without
  // textures is the text the generator gives with textures off.
  GeneratorOptions Off;
  Off.TexturePercent = 0;
  unsigned Same = 0;
  for (uint64_t Seed = 1; Seed <= 80; ++Seed) {
    GeneratedShader G = generateShader(Seed), H = generateShader(Seed, Off);
    EXPECT_EQ(textureParams(H), 0u);
    EXPECT_EQ(H.Source.find("texture"), std::string::npos) << Seed;
    if (textureParams(G))
      continue;
    EXPECT_EQ(G.Source, H.Source) << "seed " << Seed;
    ++Same;
  }
  EXPECT_GT(Same, 40u);
}

TEST(ShaderGeneratorTest, TextureLookupsVaryTheirCoordinates) {
  // Lookups of both kinds, at coordinates built from the surface, the
  // pixel inputs and the control parameters, under branches and in loops,
  // and Textures passed on to helpers.
  const char *Constructs[] = {"texture(t",
                              "texture1(t",
                              "texture(a",
                              "texture1(a",
                              "Vec st = surface_st();",
                              "surface_st().",
                              "st.x * p",
                              "st.y * p",
                              "(double)i * ",
                              "(double)j * ",
                              "(depth * ",
                              "Texture t0",
                              "Texture t1",
                              ", Texture a"};
  std::set<std::string> Missing(std::begin(Constructs), std::end(Constructs));
  unsigned Nested = 0, Textured = 0;
  for (uint64_t Seed = 1; Seed <= 200; ++Seed) {
    GeneratedShader G = generateShader(Seed);
    if (!textureParams(G))
      continue;
    ++Textured;
    for (auto It = Missing.begin(); It != Missing.end();)
      It = G.Source.find(*It) != std::string::npos ? Missing.erase(It)
                                                   : std::next(It);
    // A lookup on a line inside a block of the shader (indented deeper
    // than its top level) is under control flow.
    bool InShader = false;
    for (const std::string &L : splitLines(G.Source)) {
      InShader |= L.rfind("void Fuzz", 0) == 0;
      if (InShader && L.rfind("    ", 0) == 0 &&
          L.find("texture") != std::string::npos) {
        ++Nested;
        break;
      }
    }
  }
  for (const std::string &M : Missing)
    ADD_FAILURE() << "no generated shader contains '" << M << "'";
  EXPECT_GT(Textured, 30u);
  EXPECT_GT(Nested, 10u);
}

TEST(ShaderGeneratorTest, ShadersCoverTheDialect) {
  // Each construct appears in some of the first 200 shaders.
  const char *Constructs[] = {
      "while (",       "do {",
      "for (int ",     " ? ",
      "} else {",      "} else if (",
      "return;",       "noise(",
      "VecNormalize(", "VecCross(",
      "VecDot(",       "trans_vector(model_inverse, world_position)",
      "pow(fabs(",     "sqrt(fabs(",
      "smoothstep(",   "mix(",
      "clamp(",        "floor(",
      "exp(clamp(",    "fmin(",
      "fmax(",         "sin(",
      "cos(",          "atan2(",
      "asin(clamp(",   "tan(",
      "fz_int(",       "bool ",
      " % ",           "(i % ",
      "(j % ",         "depth * ",
      "double fzh",    "int fzh",
      "Vec fzh",       "SetPixelColor(j, i, rgb, dib);",
      "+= ",           ".x = ",
      "texture(",      "texture1("};
  std::set<std::string> Missing(std::begin(Constructs), std::end(Constructs));
  unsigned IntParams = 0, DoubleParams = 0;
  for (uint64_t Seed = 1; Seed <= 200; ++Seed) {
    GeneratedShader G = generateShader(Seed);
    for (auto It = Missing.begin(); It != Missing.end();)
      It = G.Source.find(*It) != std::string::npos ? Missing.erase(It)
                                                   : std::next(It);
    for (const GeneratedParam &P : G.Params)
      (P.IsInt ? IntParams : DoubleParams) += 1;
    // The reducer's loop-termination check holds on every generated shader
    // (the wN convention of ShaderGenerator.cpp).
    EXPECT_TRUE(loopsTerminate(splitLines(G.Source))) << "seed " << Seed;
    // No division by anything but a non-zero constant or 1 + |x|.
    for (size_t At = G.Source.find(" / "); At != std::string::npos;
         At = G.Source.find(" / ", At + 1)) {
      std::string Rest = G.Source.substr(At + 3, 16);
      if (Rest.rfind("(1.0 + fabs(", 0) == 0)
        continue;
      const char *Num = Rest.c_str() + (Rest[0] == '(' ? 1 : 0);
      EXPECT_NE(std::strtod(Num, nullptr), 0.0)
          << "seed " << Seed << ": " << Rest;
    }
  }
  for (const std::string &M : Missing)
    ADD_FAILURE() << "no generated shader contains '" << M << "'";
  EXPECT_GT(IntParams, 100u);
  EXPECT_GT(DoubleParams, 100u);
}

TEST(FixtureTest, SurfaceCoordinatesAndImages) {
  const Fixture &F = fixture();
  // Every object pixel has surface coordinates and a footprint.
  for (const PixelSpan &S : F.Spans)
    for (size_t K = 0; K < S.size(); ++K) {
      ASSERT_TRUE(S.DsDx[K] != 0 || S.DsDy[K] != 0);
      ASSERT_TRUE(S.DtDx[K] != 0 || S.DtDy[K] != 0);
      ASSERT_TRUE(std::isfinite(S.S[K]) && std::isfinite(S.T[K]));
    }
  // Coordinates a renderer gives are kept.
  GBuffer G = F.G;
  G.S.assign(G.pixelCount(), 0.25f);
  fillSurfaceCoordinates(G);
  EXPECT_EQ(G.S, Plane<float>(G.pixelCount(), 0.25f));

  ASSERT_EQ(F.ImageHandles.size(), NumFixtureImages);
  ASSERT_EQ(fixtureImageNames().size(), NumFixtureImages);
  std::set<double> Handles(F.ImageHandles.begin(), F.ImageHandles.end());
  EXPECT_EQ(Handles.size(), NumFixtureImages);
  for (size_t K = 0; K < NumFixtureImages; ++K) {
    EXPECT_GT(F.ImageHandles[K], 0);
    EXPECT_EQ(texturePath(F.ImageHandles[K]),
              std::filesystem::weakly_canonical(F.ImageFiles[K]).string());
  }
  // The grey image reads the same in all three channels; the others do not
  // everywhere.
  auto Read = [&](size_t Image, double S, double T, int C) {
    return lookupTexture(F.ImageHandles[Image], S, T, 0.01, 0, 0, 0.01, C);
  };
  bool ColourDiffers = false;
  for (double S = 0.05; S < 1; S += 0.1) {
    EXPECT_EQ(Read(1, S, 0.3, 0), Read(1, S, 0.3, 1));
    EXPECT_EQ(Read(1, S, 0.3, 0), Read(1, S, 0.3, 2));
    ColourDiffers |= Read(0, S, 0.3, 0) != Read(0, S, 0.3, 2);
  }
  EXPECT_TRUE(ColourDiffers);
  // Written again into the same folder, the files are the same.
  auto Again =
      writeFixtureImages(std::filesystem::path(F.ImageFiles[0]).parent_path());
  ASSERT_TRUE(Again) << Again.message();
  EXPECT_EQ(*Again, F.ImageFiles);
}

TEST(FixtureTest, CaseTextureNumbersBecomeHandles) {
  auto S =
      Shader::compileSource(*Shader::shippedSource("textured"), "textured.c");
  ASSERT_TRUE(S) << S.message();
  const Fixture &F = fixture();
  int Albedo = (*S)->findParam("albedo"), Rough = (*S)->findParam("roughness");
  ASSERT_GE(Albedo, 0);
  std::vector<double> Case = (*S)->defaultValues(), Out;
  Case[size_t(Albedo)] = 2;
  Case[size_t(Rough)] = 0;
  std::string Error;
  ASSERT_TRUE(F.kernelValues(**S, Case, Out, Error)) << Error;
  EXPECT_EQ(Out[size_t(Albedo)], F.ImageHandles[1]);
  EXPECT_EQ(Out[size_t(Rough)], 0);
  for (size_t K = 0; K < Case.size(); ++K)
    if (int(K) != Albedo)
      EXPECT_EQ(Out[K], Case[K]);
  for (double Bad : {4.0, 1.5, -1.0}) {
    Case[size_t(Albedo)] = Bad;
    EXPECT_FALSE(F.kernelValues(**S, Case, Out, Error)) << Bad;
    EXPECT_NE(Error.find("albedo"), std::string::npos) << Error;
  }
  // randomValue gives image numbers, each of them in time.
  Random R(3);
  std::set<double> Seen;
  for (int K = 0; K < 200; ++K)
    Seen.insert(randomValue((*S)->params()[size_t(Albedo)], R));
  EXPECT_EQ(Seen, (std::set<double>{0, 1, 2, 3}));
}

TEST(DifferentialTest, TexturedPassesOnItsTextures) {
  // The shipped textured shader on the fixture's images: specialized on
  // each Texture and on the lighting, whose reader takes the lookups from
  // the cache.
  auto S =
      Shader::compileSource(*Shader::shippedSource("textured"), "textured.c");
  ASSERT_TRUE(S) << S.message();
  KernelConfig KC;
  KC.DoubleOutput = true;
  auto Orig = compileOriginal(**S, KC);
  ASSERT_TRUE(Orig) << Orig.message();
  Random R(9);
  for (std::vector<std::string> Set : {std::vector<std::string>{"albedo"},
                                       {"roughness"},
                                       {"scale"},
                                       {"lx", "albedo"}}) {
    TestCase C = makeCase(**S, Set, 2, R);
    CaseResult Res = runCase(**S, **Orig, C, fixture());
    EXPECT_EQ(Res.V, Verdict::Pass) << Set[0] << ": " << Res.Message;
    EXPECT_FALSE(Res.Unspecialized) << Res.Reason;
  }
}

/// The first generated shader from Seed on with a Texture parameter and
/// lookups in it.
GeneratedShader texturedShader(uint64_t Seed) {
  for (;; ++Seed) {
    GeneratedShader G = generateShader(Seed);
    if (textureParams(G) && G.Source.find("texture") != std::string::npos)
      return G;
  }
}

TEST(DifferentialTest, GeneratedShadersWithLookupsPass) {
  KernelConfig KC;
  KC.DoubleOutput = true;
  unsigned Tested = 0;
  bool SawImage = false;
  for (uint64_t Seed = 1; Tested < 3; ++Seed) {
    GeneratedShader G = texturedShader(Seed);
    Seed = G.Seed;
    ++Tested;
    auto S = Shader::compileSource(G.Source, G.Name + ".c");
    ASSERT_TRUE(S) << "seed " << G.Seed << "\n" << S.message() << G.Source;
    auto Orig = compileOriginal(**S, KC);
    ASSERT_TRUE(Orig) << Orig.message();
    Random R(G.Seed);
    for (const GeneratedParam &P : G.Params) {
      TestCase C = makeCase(**S, {P.Name}, 2, R);
      // Each Texture shows an image to the loader and another to a reader.
      for (size_t K = 0; K < G.Params.size(); ++K)
        if (G.Params[K].IsTexture) {
          C.V0[K] = 1 + double(K % NumFixtureImages);
          C.V1[0][K] = P.Name == G.Params[K].Name ? 3 : C.V0[K];
          C.V1[1][K] = P.Name == G.Params[K].Name ? 0 : C.V0[K];
        }
      CaseResult Res = runCase(**S, **Orig, C, fixture());
      EXPECT_EQ(Res.V, Verdict::Pass) << "seed " << G.Seed << " {" << P.Name
                                      << "}: " << Res.Message << G.Source;
    }
    // The images are really read: an image and none give other colours
    // (unless the lookups do not reach the output).
    std::vector<double> With, Without;
    std::string Error;
    std::vector<double> Case = (*S)->defaultValues();
    for (size_t K = 0; K < G.Params.size(); ++K)
      if (G.Params[K].IsTexture)
        Case[K] = 1;
    ASSERT_TRUE(fixture().kernelValues(**S, Case, With, Error)) << Error;
    Without = (*S)->defaultValues();
    for (size_t Obj = 0; Obj < fixture().Spans.size(); ++Obj) {
      const PixelSpan &Span = fixture().Spans[Obj];
      if (!Span.size())
        continue;
      ColourPlanes A, B;
      const ObjectGeometry &Geo = fixture().G.Objects[Obj];
      ASSERT_TRUE((*Orig)->run(Span, makeUniforms(Geo, With), A));
      ASSERT_TRUE((*Orig)->run(Span, makeUniforms(Geo, Without), B));
      SawImage |= std::memcmp(A.R.data(), B.R.data(), 8 * A.R.size()) ||
                  std::memcmp(A.G.data(), B.G.data(), 8 * A.G.size()) ||
                  std::memcmp(A.B.data(), B.B.data(), 8 * A.B.size());
    }
  }
  EXPECT_TRUE(SawImage);
}

TEST(DifferentialTest, PhongPassesOnEverySingleParameter) {
  auto S = Shader::compileSource(*Shader::shippedSource("phong"), "phong.c");
  ASSERT_TRUE(S) << S.message();
  KernelConfig KC;
  KC.DoubleOutput = true;
  auto Orig = compileOriginal(**S, KC);
  ASSERT_TRUE(Orig) << Orig.message();
  Random R(5);
  for (const ParamInfo &P : (*S)->params()) {
    TestCase C = makeCase(**S, {P.Name}, 2, R);
    CaseResult Res = runCase(**S, **Orig, C, fixture());
    EXPECT_EQ(Res.V, Verdict::Pass) << P.Name << ": " << Res.Message;
    // The loader's frame and the two readers'.
    EXPECT_EQ(Res.Comparisons, 3 * fixture().pixelCount());
  }
}

TEST(DifferentialTest, CatchesAReaderThatDiffers) {
  // Compare the specialized shader against a different original: the
  // colour differs by one unit in the last place of one component.
  std::string Src = *Shader::shippedSource("phong");
  std::string Other = Src;
  size_t At = Other.find("SetPixelColor(j, i, rgb, dib);");
  ASSERT_NE(At, std::string::npos);
  Other.insert(At, "rgb.y = rgb.y * (1.0 + 0x1p-52);\n");
  auto S = Shader::compileSource(Src, "phong.c");
  auto T = Shader::compileSource(Other, "phong2.c");
  ASSERT_TRUE(S && T);
  KernelConfig KC;
  KC.DoubleOutput = true;
  auto Orig = compileOriginal(**T, KC);
  ASSERT_TRUE(Orig) << Orig.message();
  Random R(6);
  TestCase C = makeCase(**S, {"specular"}, 1, R);
  CaseResult Res = runCase(**S, **Orig, C, fixture());
  EXPECT_EQ(Res.V, Verdict::Mismatch);
  EXPECT_GT(Res.First.Differing, 0u);
  EXPECT_FALSE(Res.First.NaNOnly);
  EXPECT_NE(Res.Message.find("g: original"), std::string::npos) << Res.Message;
}

TEST(DifferentialTest, CasesRoundTripThroughTheHeader) {
  auto S = Shader::compileSource(*Shader::shippedSource("phong"), "phong.c");
  ASSERT_TRUE(S);
  Random R(7);
  TestCase C = makeCase(**S, {"ks", "lx"}, 3, R);
  C.V0[0] = 0.1; // not exactly representable: needs all 17 digits
  std::string Text = "/*\n" + formatCase(C, (*S)->params(), 40, 30) + " */\n";
  TestCase D;
  int W, H;
  std::string Err;
  ASSERT_TRUE(parseCase(Text, D, W, H, Err)) << Err;
  EXPECT_EQ(W, 40);
  EXPECT_EQ(H, 30);
  EXPECT_EQ(D.Set, C.Set);
  ASSERT_EQ(D.V0.size(), C.V0.size());
  EXPECT_EQ(0, std::memcmp(D.V0.data(), C.V0.data(), 8 * C.V0.size()));
  ASSERT_EQ(D.V1.size(), 3u);
  for (size_t K = 0; K < 3; ++K)
    EXPECT_EQ(D.V1[K], C.V1[K]);
  EXPECT_FALSE(parseCase("no case here", D, W, H, Err));
}

TEST(DifferentialTest, SetsDifferOnlyInTheirParameters) {
  GeneratedShader G = generateShader(11);
  auto S = Shader::compileSource(G.Source, G.Name + ".c");
  ASSERT_TRUE(S) << S.message();
  Random R(8);
  std::string P = (*S)->params()[0].Name;
  TestCase C = makeCase(**S, {P}, 4, R);
  for (const auto &V : C.V1)
    for (size_t K = 1; K < V.size(); ++K)
      EXPECT_EQ(V[K], C.V0[K]);
  for (size_t K = 0; K < C.V0.size(); ++K) {
    const ParamInfo &PI = (*S)->params()[K];
    bool Texture = PI.Type == ParamInfo::Kind::Texture;
    EXPECT_GE(C.V0[K], Texture ? 0 : PI.Min);
    EXPECT_LE(C.V0[K], Texture ? NumFixtureImages : PI.Max);
  }
}

TEST(DifferentialTest, TexturedCasesRoundTripAndNameTheirImages) {
  GeneratedShader G = texturedShader(1);
  auto S = Shader::compileSource(G.Source, G.Name + ".c");
  ASSERT_TRUE(S) << S.message();
  Random R(10);
  std::string T;
  for (const GeneratedParam &P : G.Params)
    if (P.IsTexture)
      T = P.Name;
  TestCase C = makeCase(**S, {T}, 2, R);
  int K = (*S)->findParam(T);
  C.V0[size_t(K)] = 2;
  C.V1[0][size_t(K)] = 0;
  std::string Text = "/*\n" + formatCase(C, (*S)->params(), 32, 24) + " */\n";
  TestCase D;
  int W, H;
  std::string Err;
  ASSERT_TRUE(parseCase(Text, D, W, H, Err)) << Err;
  EXPECT_EQ(D.V0, C.V0);
  EXPECT_EQ(D.V1, C.V1);
  std::string Words = formatValues((*S)->params(), C.V0);
  EXPECT_NE(Words.find(T + "=image2"), std::string::npos) << Words;
  EXPECT_NE(formatValues((*S)->params(), C.V1[0]).find(T + "=none"),
            std::string::npos);
  // The saved case replays through runSource.
  CaseResult Res = runSource(G.Source, G.Name + ".c", D, fixture());
  EXPECT_EQ(Res.V, Verdict::Pass) << Res.Message;
}

TEST(ReducerTest, LoopsMustKeepTheirStep) {
  EXPECT_TRUE(loopsTerminate(
      {"int w1 = 0;", "while (w1 < 3) {", "  x = 1;", "  w1 = w1 + 1;", "}"}));
  EXPECT_TRUE(
      loopsTerminate({"while (d < 2.0 && w1 < 3) {", "w1 = w1 + 1;", "}"}));
  // The step under an if: the loop might not terminate.
  EXPECT_FALSE(loopsTerminate(
      {"while (w1 < 3) {", "if (c) {", "x = 1;", "w1 = w1 + 1;", "}", "}"}));
  // No step at all, or the step of another counter.
  EXPECT_FALSE(loopsTerminate({"while (w1 < 3) {", "x = 1;", "}"}));
  EXPECT_FALSE(loopsTerminate({"while (w1 < 3) {", "w2 = w2 + 1;", "}"}));
  // A bound that is not a constant does not count.
  EXPECT_FALSE(loopsTerminate({"while (w1 < n) {", "w1 = w1 + 1;", "}"}));
  // do loops: the closer carries the bound; it must close a do.
  EXPECT_TRUE(loopsTerminate({"do {", "w3 = w3 + 1;", "} while (w3 < 4);"}));
  EXPECT_FALSE(
      loopsTerminate({"if (c) {", "w3 = w3 + 1;", "} while (w3 < 4);"}));
  EXPECT_FALSE(loopsTerminate({"do {", "w3 = w3 + 1;", "}"}));
  // Unbalanced.
  EXPECT_FALSE(loopsTerminate({"if (c) {"}));
  EXPECT_FALSE(loopsTerminate({"}"}));
}

TEST(ReducerTest, FindsTheTwoLinesThatMatter) {
  std::string Src = "#pragma keep\n";
  for (int K = 0; K < 40; ++K)
    Src += "x" + std::to_string(K) + ";\n";
  Src += "if (c) {\n  y;\n  w1 = w1 + 1;\n}\n";
  auto Pred = [](const std::string &S) {
    return S.find("x7;") != std::string::npos &&
           S.find("x31;") != std::string::npos;
  };
  ReduceStats St;
  std::string Out = reduceSource(Src, Pred, {}, &St);
  EXPECT_EQ(Out, "#pragma keep\nx7;\nx31;\n");
  EXPECT_EQ(St.LinesAfter, 3u);
  EXPECT_GT(St.Tests, 0u);
}

TEST(ReducerTest, NeverBreaksALoopStep) {
  std::string Src = "while (w1 < 5) {\n"
                    "  if (c) {\n"
                    "    a;\n"
                    "  }\n"
                    "  w1 = w1 + 1;\n"
                    "}\n";
  // A predicate that would like the step gone.
  auto Pred = [](const std::string &S) {
    return S.find("a;") != std::string::npos;
  };
  std::string Out = reduceSource(Src, Pred);
  EXPECT_TRUE(loopsTerminate(splitLines(Out))) << Out;
  EXPECT_NE(Out.find("a;"), std::string::npos);
}

TEST(ReducerTest, ReducesAGeneratedShaderKeepingItValid) {
  // Reduce on "still compiles and still has a noise call": the result must
  // compile and be much smaller.
  GeneratedShader G;
  for (uint64_t Seed = 1;; ++Seed) {
    G = generateShader(Seed);
    if (G.Source.find("noise(") != std::string::npos &&
        G.Source.find("while (") != std::string::npos)
      break;
  }
  auto Pred = [&](const std::string &S) {
    return S.find("noise(") != std::string::npos &&
           bool(Shader::compileSource(S, "r.c"));
  };
  ReduceStats St;
  std::string Out = reduceSource(G.Source, Pred, {}, &St);
  EXPECT_TRUE(Pred(Out)) << Out;
  EXPECT_LT(St.LinesAfter, St.LinesBefore);
  EXPECT_LE(St.LinesAfter, G.Params.size() + 12) << Out;
}

} // namespace
