//===- Frontend/Frontend.h - Shader front end internals ---------*- C++ -*-===//
///
/// \file
/// The pieces of the front end: clang in-process with the dialect checker
/// (DialectChecker.cpp), and canonicalization of the emitted module into the
/// scalar `sj.shade` function every later stage works on (Canonicalize.cpp).
///
//===----------------------------------------------------------------------===//
#ifndef SHADERJIT_FRONTEND_FRONTEND_H
#define SHADERJIT_FRONTEND_FRONTEND_H

#include "shaderjit/Diagnostic.h"
#include "shaderjit/Shader.h"

#include <memory>
#include <string>
#include <vector>

namespace clang {
class ASTConsumer;
class CompilerInstance;
} // namespace clang

namespace llvm {
class Error;
template <typename T> class Expected;
class Function;
class LLVMContext;
class Module;
} // namespace llvm

namespace shaderjit {

/// What the dialect checker learned about the shader function.
struct ShaderInterface {
  std::string FunctionName;
  std::vector<ParamInfo> Params;
};

/// The AST consumer that enforces the dialect (docs/dialect.md) and reads
/// `#pragma shaderjit param` metadata; it registers the pragma handler with
/// CI's preprocessor. Violations are reported through CI's diagnostics.
std::unique_ptr<clang::ASTConsumer>
createDialectChecker(clang::CompilerInstance &CI, ShaderInterface &Out);

/// Rewrites the module clang emitted into canonical form: a function
/// `sj.shade` taking every standard input and control parameter as a scalar
/// and returning the pixel's colour, with the shader and the library inlined
/// into it and promoted to SSA (docs/architecture.md).
llvm::Error canonicalizeShader(llvm::Module &M, const ShaderInterface &Iface);

/// Step of canonicalization (TextureLowering.cpp): surface_st()'s inputs
/// become sj.shade's arguments, and each texture lookup a call of
/// shadeabi::TextureLookup with the screen-space derivatives of its
/// coordinates.
void lowerSurfaceInputs(llvm::Function &Shade);

/// How the math library computes its exact products (shaderjit_math.h,
/// sjm_two_prod): one fused multiply-add where the host CPU has it (Host,
/// what Shader::compileSource does), or Dekker's split (Split, what a CPU
/// without FMA runs). Both give the same bits.
enum class ExactProducts { Host, Split };

/// Whether ExactProducts::Host is the fused form on this machine.
bool hostFusesExactProducts();

/// Shader::compileSource with the exact products chosen.
Result<std::shared_ptr<const Shader>>
compileShaderSource(const std::string &Source, const std::string &Name,
                    ExactProducts Products);

/// Parses a private copy of S's canonical module into Ctx.
llvm::Expected<std::unique_ptr<llvm::Module>>
loadShaderModule(const Shader &S, llvm::LLVMContext &Ctx);

} // namespace shaderjit

#endif // SHADERJIT_FRONTEND_FRONTEND_H
