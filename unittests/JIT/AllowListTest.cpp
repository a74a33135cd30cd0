//===- AllowListTest.cpp - JIT'd code reaches only allowed host symbols ---===//

#include "JIT/JIT.h"

#include "llvm/AsmParser/Parser.h"
#include "llvm/IR/LLVMContext.h"
#include "llvm/IR/Module.h"
#include "llvm/Support/SourceMgr.h"

#include "gtest/gtest.h"

using namespace llvm;
using namespace shaderjit;

namespace {

/// Compiles a module defining @f that calls the host function Callee.
Expected<std::unique_ptr<CompiledModule>> compileCall(const std::string &Decl,
                                                      const std::string &Call) {
  auto Ctx = std::make_unique<LLVMContext>();
  std::string IR = Decl + "\ndefine double @f(double %x) {\n" + Call +
                   "\n  ret double %r\n}\n";
  SMDiagnostic Err;
  std::unique_ptr<Module> M = parseAssemblyString(IR, Err, *Ctx);
  if (!M)
    return createStringError(inconvertibleErrorCode(), Err.getMessage());
  Expected<JITEngine &> E = JITEngine::get();
  if (!E)
    return E.takeError();
  return E->compile(std::move(M), std::move(Ctx), {"f"}, MathMode::Exact);
}

TEST(AllowListTest, MathLinksAndRuns) {
  auto CM = compileCall("declare double @pow(double, double)",
                        "  %r = call double @pow(double %x, double 3.0)");
  ASSERT_TRUE(bool(CM)) << toString(CM.takeError());
  auto *F = reinterpret_cast<double (*)(double)>((*CM)->symbols()[0]);
  EXPECT_EQ(F(2.0), 8.0);
}

TEST(AllowListTest, HostFunctionsDoNotLink) {
  struct Case {
    const char *Name, *Decl, *Call;
  } Cases[] = {
      {"getenv", "declare ptr @getenv(ptr)",
       "  %p = call ptr @getenv(ptr null)\n  %i = ptrtoint ptr %p to i64\n"
       "  %r = uitofp i64 %i to double"},
      {"system", "declare i32 @system(ptr)",
       "  %s = call i32 @system(ptr null)\n  %r = sitofp i32 %s to double"},
      {"puts", "declare i32 @puts(ptr)",
       "  %s = call i32 @puts(ptr null)\n  %r = sitofp i32 %s to double"},
      {"malloc", "declare ptr @malloc(i64)",
       "  %p = call ptr @malloc(i64 8)\n  %i = ptrtoint ptr %p to i64\n"
       "  %r = uitofp i64 %i to double"},
  };
  for (const Case &C : Cases) {
    auto CM = compileCall(C.Decl, C.Call);
    ASSERT_FALSE(bool(CM)) << C.Name << " linked";
    std::string Msg = toString(CM.takeError());
    EXPECT_NE(Msg.find(C.Name), std::string::npos) << Msg;
  }
}

TEST(AllowListTest, ListHasWhatCodegenIntroduces) {
  std::vector<std::string> Names = JITEngine::allowedSymbols();
  for (const char *N : {"exp2", "sincos", "memset", "memcpy", "pow", "floor"})
    EXPECT_NE(std::find(Names.begin(), Names.end(), N), Names.end()) << N;
  for (const char *N : {"system", "getenv", "puts", "malloc"})
    EXPECT_EQ(std::find(Names.begin(), Names.end(), N), Names.end()) << N;
}

} // namespace
