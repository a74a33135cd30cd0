//===- FuzzTest.cpp - The fuzzer's generator, check and reducer -----------===//
///
/// \file
/// Tests of shaderjit-fuzz's pieces (tools/shaderjit-fuzz): the generator is
/// deterministic, its shaders compile and use what the dialect offers, the
/// differential check passes on a shipped shader and catches a wrong
/// reader, cases survive a round trip through the comment header, and the
/// reducer finds small inputs without breaking loop termination.
///
//===----------------------------------------------------------------------===//

#include "Differential.h"
#include "Reducer.h"
#include "ShaderGenerator.h"

#include "shaderjit/Engine.h"
#include "shaderjit/Shader.h"

#include "gtest/gtest.h"

#include <cstdlib>
#include <cstring>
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

TEST(ShaderGeneratorTest, ShadersCompileWithTheirParameters) {
  for (uint64_t Seed = 1; Seed <= 60; ++Seed) {
    GeneratedShader G = generateShader(Seed);
    auto S = Shader::compileSource(G.Source, G.Name + ".c");
    ASSERT_TRUE(S) << "seed " << Seed << "\n" << S.message() << G.Source;
    EXPECT_EQ((*S)->name(), G.Name);
    const auto &Ps = (*S)->params();
    ASSERT_EQ(Ps.size(), G.Params.size());
    EXPECT_GE(Ps.size(), 2u);
    EXPECT_LE(Ps.size(), 8u);
    for (size_t K = 0; K < Ps.size(); ++K) {
      EXPECT_EQ(Ps[K].Name, G.Params[K].Name);
      EXPECT_EQ(Ps[K].Type == ParamInfo::Kind::Int, G.Params[K].IsInt);
      EXPECT_TRUE(Ps[K].HasRange && Ps[K].HasDefault);
      EXPECT_EQ(Ps[K].Min, G.Params[K].Min);
      EXPECT_EQ(Ps[K].Max, G.Params[K].Max);
      EXPECT_EQ(Ps[K].Default, G.Params[K].Default);
    }
  }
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
      "+= ",           ".x = "};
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
    EXPECT_GE(C.V0[K], PI.Min);
    EXPECT_LE(C.V0[K], PI.Max);
  }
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
