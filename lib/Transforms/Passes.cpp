//===- Passes.cpp - Register shaderjit's passes ---------------------------===//

#include "Transforms/Passes.h"
#include "Analysis/CachingAnalysis.h"
#include "Analysis/DependenceAnalysis.h"
#include "Transforms/SplitShader.h"

#include "llvm/Passes/PassBuilder.h"
#include "llvm/Support/raw_ostream.h"

using namespace llvm;

namespace shaderjit {

void registerShaderjitPasses(PassBuilder &PB) {
  PB.registerAnalysisRegistrationCallback([](FunctionAnalysisManager &FAM) {
    FAM.registerPass([] { return ControlRegionsAnalysis(); });
    FAM.registerPass([] { return DependenceAnalysis(); });
    FAM.registerPass([] { return VaryingAnalysis(); });
    FAM.registerPass([] { return CachingAnalysis(); });
  });
  PB.registerPipelineParsingCallback(
      [](StringRef Name, FunctionPassManager &FPM,
         ArrayRef<PassBuilder::PipelineElement>) {
        if (Name == "print<shaderjit-deps>") {
          FPM.addPass(DependenceAnalysisPrinterPass(outs()));
          return true;
        }
        if (Name == "print<shaderjit-caching>") {
          FPM.addPass(CachingAnalysisPrinterPass(outs()));
          return true;
        }
        // require<...> and invalidate<...>, for testing the invalidation.
        return parseAnalysisUtilityPasses<ControlRegionsAnalysis>(
                   "shaderjit-regions", Name, FPM) ||
               parseAnalysisUtilityPasses<DependenceAnalysis>("shaderjit-deps",
                                                              Name, FPM) ||
               parseAnalysisUtilityPasses<VaryingAnalysis>("shaderjit-varying",
                                                           Name, FPM) ||
               parseAnalysisUtilityPasses<CachingAnalysis>("shaderjit-caching",
                                                           Name, FPM);
      });
  PB.registerPipelineParsingCallback(
      [](StringRef Name, ModulePassManager &MPM,
         ArrayRef<PassBuilder::PipelineElement>) {
        if (Name == "shaderjit-split") {
          MPM.addPass(SplitShaderPass());
          return true;
        }
        return false;
      });
}

} // namespace shaderjit
