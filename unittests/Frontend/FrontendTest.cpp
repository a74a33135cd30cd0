//===- FrontendTest.cpp - The shader front end ----------------------------===//

#include "Frontend/Frontend.h"
#include "Support/ShadeABI.h"
#include "shaderjit/Shader.h"

#include "llvm/IR/InstIterator.h"
#include "llvm/IR/Instructions.h"
#include "llvm/IR/IntrinsicInst.h"
#include "llvm/IR/LLVMContext.h"
#include "llvm/IR/Module.h"
#include "llvm/IR/Operator.h"
#include "llvm/IR/Verifier.h"

#include "gtest/gtest.h"

#include <cmath>
#include <set>

using namespace shaderjit;

namespace {

const std::string PhongPath = SHADERJIT_SOURCE_DIR "/shaders/phong.c";

TEST(FrontendTest, AcceptsFigureOneWithItsTenParametersInOrder) {
  auto S = Shader::compileFile(PhongPath);
  ASSERT_TRUE(S) << S.message();
  EXPECT_EQ((*S)->name(), "Phong");
  std::vector<std::string> Names;
  for (const ParamInfo &P : (*S)->params()) {
    Names.push_back(P.Name);
    EXPECT_EQ(P.Type, ParamInfo::Kind::Double);
  }
  EXPECT_EQ(Names,
            (std::vector<std::string>{"red", "green", "blue", "specular", "ks",
                                      "kd", "ambient", "lx", "ly", "lz"}));
}

TEST(FrontendTest, ReadsParameterMetadata) {
  auto S = Shader::compileFile(PhongPath);
  ASSERT_TRUE(S) << S.message();
  const ParamInfo &Spec = (*S)->params()[3];
  EXPECT_TRUE(Spec.HasDefault);
  EXPECT_TRUE(Spec.HasRange);
  EXPECT_EQ(Spec.Default, 20);
  EXPECT_EQ(Spec.Min, 1);
  EXPECT_EQ(Spec.Max, 200);
  EXPECT_EQ((*S)->params()[7].Default, -6); // a negative default parses
}

TEST(FrontendTest, ParametersWithoutMetadataAndIntParameters) {
  const char *Src =
      "void S(int i, int j, Vec e, Vec n, Flt d, Matrix v, Matrix m,\n"
      "       Matrix s, PImageStruct dib, double gain, int count) {\n"
      "  SetPixelColor(j, i, vec(gain, count, 0), dib);\n"
      "}\n";
  auto S = Shader::compileSource(Src, "plain.c");
  ASSERT_TRUE(S) << S.message();
  ASSERT_EQ((*S)->params().size(), 2u);
  EXPECT_FALSE((*S)->params()[0].HasDefault);
  EXPECT_FALSE((*S)->params()[0].HasRange);
  EXPECT_EQ((*S)->params()[1].Type, ParamInfo::Kind::Int);
  EXPECT_EQ((*S)->findParam("count"), 1);
  EXPECT_EQ((*S)->findParam("nope"), -1);
}

TEST(FrontendTest, TexturesAfterEightDoublesAreParametersToo) {
  // The x86-64 ABI passes a Texture (a struct of one double) in memory once
  // the eight SSE registers are taken (depth and seven doubles here): the
  // wrapper passes it a copy of the handle (regression 007 of the fuzzer).
  const char *Src =
      "void S(int i, int j, Vec e, Vec n, Flt d, Matrix v, Matrix m,\n"
      "       Matrix s, PImageStruct dib, double a, double b, double c,\n"
      "       double f, double g, double h, double k, Texture early,\n"
      "       Texture late, int count, Texture last) {\n"
      "  Vec st = surface_st();\n"
      "  Vec rgb = VecAdd(texture(early, st.x, a), texture(late, b, st.y));\n"
      "  rgb.z = texture1(last, c + f + g, h + k + count);\n"
      "  SetPixelColor(j, i, rgb, dib);\n"
      "}\n";
  auto S = Shader::compileSource(Src, "late.c");
  ASSERT_TRUE(S) << S.message();
  ASSERT_EQ((*S)->params().size(), 11u);
  for (const char *T : {"early", "late", "last"})
    EXPECT_EQ((*S)->params()[size_t((*S)->findParam(T))].Type,
              ParamInfo::Kind::Texture)
        << T;
  EXPECT_EQ((*S)->params()[9].Type, ParamInfo::Kind::Int);
  // Each Texture's handle reaches a lookup.
  llvm::LLVMContext Ctx;
  auto M = loadShaderModule(**S, Ctx);
  ASSERT_TRUE(bool(M)) << llvm::toString(M.takeError());
  llvm::Function *F = (*M)->getFunction(shadeabi::ShadeFunction);
  ASSERT_NE(F, nullptr);
  EXPECT_FALSE(llvm::verifyFunction(*F, &llvm::errs()));
  for (llvm::Instruction &I : llvm::instructions(*F))
    EXPECT_FALSE(llvm::isa<llvm::AllocaInst>(I)) << "the copy is promoted";
  std::set<unsigned> Handles;
  for (llvm::Instruction &I : llvm::instructions(*F))
    if (auto *C = llvm::dyn_cast<llvm::CallInst>(&I))
      if (C->getCalledFunction() &&
          C->getCalledFunction()->getName() == shadeabi::TextureLookup)
        if (auto *A = llvm::dyn_cast<llvm::Argument>(C->getArgOperand(0)))
          Handles.insert(A->getArgNo() - shadeabi::ArgFirstParam);
  EXPECT_EQ(Handles, (std::set<unsigned>{7, 8, 10}));
}

TEST(FrontendTest, ExplicitIncludeOfTheDialectHeaderIsHarmless) {
  const char *Src =
      "#include <shaderjit.h>\n"
      "void S(int i, int j, Vec e, Vec n, Flt d, Matrix v, Matrix m,\n"
      "       Matrix s, PImageStruct dib, double k) {\n"
      "  SetPixelColor(j, i, vec(noise(vec(k, i, j)), 0, 0), dib);\n"
      "}\n";
  auto S = Shader::compileSource(Src, "inc.c");
  EXPECT_TRUE(S) << S.message();
}

TEST(FrontendTest, HelpersAreInlinedAndTheShaderIsTheLastFunction) {
  const char *Src =
      "static double sq(double x) { return x * x; }\n"
      "double twice(double x) { return sq(x) + sq(x); }\n"
      "void S(int i, int j, Vec e, Vec n, Flt d, Matrix v, Matrix m,\n"
      "       Matrix s, PImageStruct dib, double k) {\n"
      "  SetPixelColor(j, i, vec(twice(k), 0, 0), dib);\n"
      "}\n";
  auto S = Shader::compileSource(Src, "helpers.c");
  ASSERT_TRUE(S) << S.message();
  EXPECT_EQ((*S)->name(), "S");
  llvm::LLVMContext Ctx;
  auto M = loadShaderModule(**S, Ctx);
  ASSERT_TRUE(bool(M));
  // Only the canonical function remains.
  unsigned Defined = 0;
  for (llvm::Function &F : **M)
    Defined += !F.isDeclaration();
  EXPECT_EQ(Defined, 1u);
}

TEST(FrontendTest, CanonicalFormIsScalarSSAWithPureCallsOnly) {
  auto S = Shader::compileFile(PhongPath);
  ASSERT_TRUE(S) << S.message();
  llvm::LLVMContext Ctx;
  auto M = loadShaderModule(**S, Ctx);
  ASSERT_TRUE(bool(M)) << llvm::toString(M.takeError());
  llvm::Function *F = (*M)->getFunction(shadeabi::ShadeFunction);
  ASSERT_NE(F, nullptr);
  EXPECT_EQ(F->arg_size(), shadeabi::ArgFirstParam + 10);
  EXPECT_FALSE(llvm::verifyFunction(*F, &llvm::errs()));
  EXPECT_TRUE(
      F->getAttributes().hasParamAttr(shadeabi::ArgDepth, shadeabi::PixelAttr));
  EXPECT_FALSE(
      F->getAttributes().hasParamAttr(shadeabi::ArgEye, shadeabi::PixelAttr));
  // pow is shaderjit's own library, inlined: what remains of calls are the
  // exact intrinsics (sqrt, fabs, floor, ...; fma in the library's exact
  // products on FMA hosts), never a transcendental one, no saturating
  // conversion (they are compares, selects and a plain conversion, which
  // vectorize), and no minnum or maxnum (fmin and fmax are compares and
  // selects that order the zeros).
  for (llvm::Instruction &I : llvm::instructions(*F)) {
    EXPECT_FALSE(llvm::isa<llvm::AllocaInst>(I)) << "not promoted to SSA";
    EXPECT_FALSE(llvm::isa<llvm::StoreInst>(I));
    if (auto *II = llvm::dyn_cast<llvm::IntrinsicInst>(&I)) {
      namespace In = llvm::Intrinsic;
      static const In::ID Exact[] = {In::sqrt,     In::fabs,  In::floor,
                                     In::ceil,     In::trunc, In::rint,
                                     In::copysign, In::fma};
      EXPECT_TRUE(llvm::is_contained(Exact, II->getIntrinsicID()))
          << "not an exact intrinsic: "
          << II->getCalledFunction()->getName().str();
    } else {
      EXPECT_FALSE(llvm::isa<llvm::CallBase>(I)) << "non-intrinsic call";
    }
  }
  // No fast-math flags: exact mode keeps IEEE semantics as written.
  for (llvm::Instruction &I : llvm::instructions(*F))
    if (llvm::isa<llvm::FPMathOperator>(I))
      EXPECT_FALSE(I.getFastMathFlags().any()) << "fast-math flag on an op";
}

TEST(FrontendTest, IRHashIdentifiesTheShader) {
  auto A = Shader::compileFile(PhongPath);
  auto B = Shader::compileFile(PhongPath);
  ASSERT_TRUE(A && B);
  EXPECT_EQ((*A)->irHash(), (*B)->irHash());
  const char *Src =
      "void S(int i, int j, Vec e, Vec n, Flt d, Matrix v, Matrix m,\n"
      "       Matrix s, PImageStruct dib, double k) {\n"
      "  SetPixelColor(j, i, vec(k, 0, 0), dib);\n"
      "}\n";
  auto C = Shader::compileSource(Src, "c.c");
  ASSERT_TRUE(C);
  EXPECT_NE((*A)->irHash(), (*C)->irHash());
}

TEST(FrontendTest, ShippedShadersCompile) {
  for (const std::string &Name : Shader::shippedNames()) {
    auto Src = Shader::shippedSource(Name);
    ASSERT_TRUE(Src.has_value());
    auto S = Shader::compileSource(*Src, Name + ".c");
    EXPECT_TRUE(S) << Name << ": " << S.message();
  }
  EXPECT_FALSE(Shader::shippedSource("no-such-shader").has_value());
}

TEST(FrontendTest, UnreadableFileIsADiagnostic) {
  auto S = Shader::compileFile("/nonexistent/shader.c");
  ASSERT_FALSE(S);
  ASSERT_EQ(S.diagnostics().size(), 1u);
  EXPECT_EQ(S.diagnostics()[0].File, "/nonexistent/shader.c");
  EXPECT_NE(S.diagnostics()[0].Message.find("cannot read"), std::string::npos);
}

TEST(FrontendTest, ParamValuesAreChecked) {
  auto S = Shader::compileFile(PhongPath);
  ASSERT_TRUE(S);
  std::vector<double> V = (*S)->defaultValues();
  EXPECT_TRUE(checkParamValues(**S, V));
  V[0] = std::nan("");
  EXPECT_FALSE(checkParamValues(**S, V));
  V.pop_back();
  EXPECT_FALSE(checkParamValues(**S, V));
}

} // namespace
