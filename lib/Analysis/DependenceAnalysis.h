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

#include <memory>

namespace llvm {
class Argument;
class Loop;
class LoopInfo;
class raw_ostream;
} // namespace llvm

namespace shaderjit {

class DependenceInfo {
public:
  /// True for a seed argument or an instruction that may depend on one.
  bool isDependent(const llvm::Value *V) const {
    return Dependent.contains(V);
  }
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

  bool invalidate(llvm::Function &, const llvm::PreservedAnalyses &PA,
                  llvm::FunctionAnalysisManager::Invalidator &);

private:
  friend DependenceInfo
  computeDependence(llvm::Function &F,
                    llvm::function_ref<bool(const llvm::Argument &)> IsSeed,
                    const llvm::PostDominatorTree &PDT,
                    const llvm::LoopInfo &LI);

  llvm::DenseSet<const llvm::Value *> Dependent;
  llvm::DenseSet<const llvm::BasicBlock *> Controlled;
  llvm::SmallPtrSet<const llvm::Loop *, 4> DivergentLoops;
  std::shared_ptr<ControlRegions> Regions;
};

/// The fixed point of section 3.1 for an arbitrary seed predicate.
DependenceInfo
computeDependence(llvm::Function &F,
                  llvm::function_ref<bool(const llvm::Argument &)> IsSeed,
                  const llvm::PostDominatorTree &PDT, const llvm::LoopInfo &LI);

/// Dependence on the parameter set P (arguments marked "shaderjit.dependent").
class DependenceAnalysis : public llvm::AnalysisInfoMixin<DependenceAnalysis> {
  friend llvm::AnalysisInfoMixin<DependenceAnalysis>;
  static llvm::AnalysisKey Key;

public:
  using Result = DependenceInfo;
  Result run(llvm::Function &F, llvm::FunctionAnalysisManager &FAM);
};

/// Dependence on P or on the per-pixel inputs: the complement is uniform.
class VaryingAnalysis : public llvm::AnalysisInfoMixin<VaryingAnalysis> {
  friend llvm::AnalysisInfoMixin<VaryingAnalysis>;
  static llvm::AnalysisKey Key;

public:
  using Result = DependenceInfo;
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
