//===- Plugin.cpp - shaderjit's passes as an opt plugin -------------------===//
///
/// \file
/// `opt -load-pass-plugin shaderjit-opt-plugin.so` makes
/// `print<shaderjit-deps>`, `print<shaderjit-caching>` and `shaderjit-split`
/// (with the analyses they need) known to opt's pipeline parser, as
/// registerShaderjitPasses does for the specializer's PassBuilder, and the
/// kernel builder's `shaderjit-pixel-strips` and the JIT's
/// `shaderjit-shared-divisors`.
///
//===----------------------------------------------------------------------===//

#include "JIT/PixelStrips.h"
#include "JIT/SharedDivisors.h"
#include "Transforms/Passes.h"

#include "llvm/Config/llvm-config.h"
#include "llvm/Passes/PassBuilder.h"
#include "llvm/Passes/PassPlugin.h"

extern "C" ::llvm::PassPluginLibraryInfo LLVM_ATTRIBUTE_WEAK
llvmGetPassPluginInfo() {
  return {LLVM_PLUGIN_API_VERSION, "shaderjit", LLVM_VERSION_STRING,
          [](llvm::PassBuilder &PB) {
            shaderjit::registerShaderjitPasses(PB);
            PB.registerPipelineParsingCallback(
                [](llvm::StringRef Name, llvm::FunctionPassManager &FPM,
                   llvm::ArrayRef<llvm::PassBuilder::PipelineElement>) {
                  if (Name == "shaderjit-pixel-strips") {
                    FPM.addPass(shaderjit::PixelStripsPass());
                    return true;
                  }
                  if (Name == "shaderjit-shared-divisors" ||
                      Name == "shaderjit-shared-divisors<short-blocks>") {
                    shaderjit::SharedDivisorsPass P;
                    P.ShortBlocks = Name.ends_with("<short-blocks>");
                    FPM.addPass(std::move(P));
                    return true;
                  }
                  return false;
                });
          }};
}
