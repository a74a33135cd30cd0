//===- Analysis/CachingAnalysis.h - Static, cache, uniform, dynamic -*- C++
//-*-===//
///
/// \file
/// The caching analysis of the paper's section 3.2 in SSA form
/// (docs/specialization.md): every instruction of a shade function is
///  - Dynamic: computed by the cache reader (dependent on P, or independent
///    but recomputed there because caching it is impossible or no cheaper);
///  - Cache: independent and varying per pixel, with a reader user; the
///    loader stores it in a slot and the reader loads it;
///  - Uniform: independent and the same for every pixel; recomputed once per
///    reader run where the reader needs it, never stored per pixel;
///  - Static: independent, needed by the loader only.
///
//===----------------------------------------------------------------------===//
#ifndef SHADERJIT_ANALYSIS_CACHINGANALYSIS_H
#define SHADERJIT_ANALYSIS_CACHINGANALYSIS_H

#include "Analysis/DependenceAnalysis.h"

#include "llvm/ADT/DenseMap.h"
#include "llvm/ADT/SetVector.h"
#include "llvm/IR/PassManager.h"

namespace llvm {
class DominatorTree;
class LoopInfo;
} // namespace llvm

namespace shaderjit {

enum class CacheClass { Static, Cache, Uniform, Dynamic };

const char *cacheClassName(CacheClass C);

/// The in-memory element type of a cached value of type T: a boolean is
/// stored as one byte (i8), everything else as itself.
llvm::Type *cacheStorageType(llvm::Type *T);
/// The bytes per pixel one cached value V takes.
unsigned cacheElementBytes(const llvm::Instruction &V);

class CachingInfo {
public:
  CacheClass classify(const llvm::Instruction *I) const;
  /// Kept by the cache reader: dynamic and uniform instructions it needs,
  /// and the branches it must take.
  bool isReaderLive(const llvm::Instruction *I) const {
    return Live.contains(I);
  }
  /// The cached values, in the order they were found.
  llvm::ArrayRef<llvm::Instruction *> cacheValues() const {
    return CacheValues.getArrayRef();
  }
  bool isCached(const llvm::Instruction *I) const {
    return CacheValues.contains(const_cast<llvm::Instruction *>(I));
  }
  /// Where the loader computes and stores a cached value: its own block, or,
  /// for a value speculated out of dependent control, the anchor.
  llvm::BasicBlock *storeBlock(const llvm::Instruction *V) const;
  bool isSpeculated(const llvm::Instruction *V) const {
    return Speculated.count(V);
  }
  /// For a speculated value: the instructions the loader clones at the
  /// anchor, operands first, ending with V.
  llvm::ArrayRef<llvm::Instruction *>
  speculationChain(const llvm::Instruction *V) const;
  /// An independent value the reader recomputes instead of loading.
  bool isRematerialized(const llvm::Instruction *I) const {
    return Rematerialized.contains(I);
  }
  /// Why a rematerialized value is not cached (for --explain).
  llvm::StringRef rematerializeReason(const llvm::Instruction *I) const;

  /// The components of the returned colour (bit K for component K) that
  /// depend on P: the only ones the reader computes and writes. The others
  /// keep what the loader wrote.
  unsigned readerChannels() const { return ReaderChannels; }
  /// The value of each returned component when the return is a chain of
  /// insertvalues (empty otherwise: the reader then writes all three).
  llvm::ArrayRef<llvm::Value *> returnComponents() const { return ReturnParts; }

  const ParamDependence &dependence() const { return *Deps; }
  const ParamDependence &varying() const { return *Varying; }

  void print(llvm::raw_ostream &OS, const llvm::Function &F) const;

  /// Invalid with its own analysis, and with the dependence results it
  /// points to.
  bool invalidate(llvm::Function &F, const llvm::PreservedAnalyses &PA,
                  llvm::FunctionAnalysisManager::Invalidator &Inv);

private:
  friend class CachingAnalysis;
  const ParamDependence *Deps = nullptr;
  const ParamDependence *Varying = nullptr;
  llvm::DenseSet<const llvm::Instruction *> Live;
  llvm::SetVector<llvm::Instruction *> CacheValues;
  struct Speculation {
    llvm::BasicBlock *Anchor;
    llvm::SmallVector<llvm::Instruction *, 8> Chain;
  };
  llvm::DenseMap<const llvm::Instruction *, Speculation> Speculated;
  llvm::DenseMap<const llvm::Instruction *, const char *> Rematerialized;
  unsigned ReaderChannels = 0;
  llvm::SmallVector<llvm::Value *, 3> ReturnParts;
};

class CachingAnalysis : public llvm::AnalysisInfoMixin<CachingAnalysis> {
  friend llvm::AnalysisInfoMixin<CachingAnalysis>;
  static llvm::AnalysisKey Key;

public:
  using Result = CachingInfo;
  Result run(llvm::Function &F, llvm::FunctionAnalysisManager &FAM);
};

/// `print<shaderjit-caching>`.
class CachingAnalysisPrinterPass
    : public llvm::PassInfoMixin<CachingAnalysisPrinterPass> {
  llvm::raw_ostream &OS;

public:
  explicit CachingAnalysisPrinterPass(llvm::raw_ostream &OS) : OS(OS) {}
  llvm::PreservedAnalyses run(llvm::Function &F,
                              llvm::FunctionAnalysisManager &FAM);
  static bool isRequired() { return true; }
};

} // namespace shaderjit

#endif
