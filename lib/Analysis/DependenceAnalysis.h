//===- Analysis/DependenceAnalysis.h - Values dependent on P ----*- C++ -*-===//
///
/// \file
/// The paper's section 3.1 on SSA: which values, blocks and loops of a shade
/// function may differ between two runs that differ only in a set of seed
/// arguments. DependenceAnalysis seeds with the arguments carrying
/// "shaderjit.dependent" (the parameter set P); VaryingAnalysis seeds with
/// those and the per-pixel inputs ("shaderjit.pixel"), so that a value it
/// leaves alone is uniform: the same for every pixel of a reader run.
///
//===----------------------------------------------------------------------===//
#ifndef SHADERJIT_ANALYSIS_DEPENDENCEANALYSIS_H
#define SHADERJIT_ANALYSIS_DEPENDENCEANALYSIS_H

#include "Analysis/ControlRegions.h"

#include "llvm/ADT/DenseSet.h"
#include "llvm/ADT/SmallPtrSet.h"
#include "llvm/IR/Instruction.h"
#include "llvm/IR/PassManager.h"

namespace llvm {
class Argument;
class Loop;
class LoopInfo;
class raw_ostream;
} // namespace llvm

namespace shaderjit {

/// The values, blocks and loops that may depend on a set of seed arguments.
/// (Not llvm::DependenceInfo, the memory dependence analysis.)
class ParamDependence {
public:
  /// The fixed point of section 3.1 for an arbitrary seed predicate. Key
  /// names the analysis whose result this is: the one it is invalidated
  /// with.
  static ParamDependence
  compute(llvm::Function &F,
          llvm::function_ref<bool(const llvm::Argument &)> IsSeed,
          const ControlRegions &Regions, const llvm::LoopInfo &LI,
          llvm::AnalysisKey *Key);

  /// True for a seed argument or an instruction that may depend on one.
  bool isDependent(const llvm::Value *V) const { return Dependent.contains(V); }
  /// True for a block that runs, or runs a number of times, that depends on
  /// the seeds: in the region of a dependent branch or in a divergent loop.
  bool isControlled(const llvm::BasicBlock *BB) const {
    return Controlled.contains(BB);
  }
  /// A loop whose trip count depends on the seeds.
  bool isDivergent(const llvm::Loop *L) const {
    return DivergentLoops.contains(L);
  }
  const ControlRegions &regions() const { return *Regions; }

  void print(llvm::raw_ostream &OS, const llvm::Function &F) const;

  /// Invalid with its own analysis, and with the loops and regions it
  /// points into.
  bool invalidate(llvm::Function &F, const llvm::PreservedAnalyses &PA,
                  llvm::FunctionAnalysisManager::Invalidator &Inv);

private:
  llvm::AnalysisKey *Key = nullptr;
  llvm::DenseSet<const llvm::Value *> Dependent;
  llvm::DenseSet<const llvm::BasicBlock *> Controlled;
  llvm::SmallPtrSet<const llvm::Loop *, 4> DivergentLoops;
  const ControlRegions *Regions = nullptr;
};

/// Dependence on the parameter set P (arguments marked "shaderjit.dependent").
class DependenceAnalysis : public llvm::AnalysisInfoMixin<DependenceAnalysis> {
  friend llvm::AnalysisInfoMixin<DependenceAnalysis>;
  static llvm::AnalysisKey Key;

public:
  using Result = ParamDependence;
  Result run(llvm::Function &F, llvm::FunctionAnalysisManager &FAM);
};

/// Dependence on P or on the per-pixel inputs: the complement is uniform.
class VaryingAnalysis : public llvm::AnalysisInfoMixin<VaryingAnalysis> {
  friend llvm::AnalysisInfoMixin<VaryingAnalysis>;
  static llvm::AnalysisKey Key;

public:
  using Result = ParamDependence;
  Result run(llvm::Function &F, llvm::FunctionAnalysisManager &FAM);
};

/// `print<shaderjit-deps>`.
class DependenceAnalysisPrinterPass
    : public llvm::PassInfoMixin<DependenceAnalysisPrinterPass> {
  llvm::raw_ostream &OS;

public:
  explicit DependenceAnalysisPrinterPass(llvm::raw_ostream &OS) : OS(OS) {}
  llvm::PreservedAnalyses run(llvm::Function &F,
                              llvm::FunctionAnalysisManager &FAM);
  static bool isRequired() { return true; }
};

} // namespace shaderjit

#endif
