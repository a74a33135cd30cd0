//===- CacheLayout.cpp - Per-pixel cache slots ----------------------------===//
///
/// \file
/// 1. Each cached value needs ElemBytes = cacheElementBytes: the store size
///    of its type, with booleans widened to one byte.
/// 2. Two values interfere unless their store blocks differ and neither can
///    reach the other in the CFG: then no execution stores both, and the
///    reader, which loads on the loader's paths, never needs both.
/// 3. Values are placed largest first into the first compatible plane.
///
//===----------------------------------------------------------------------===//

#include "Transforms/CacheLayout.h"
#include "Analysis/CachingAnalysis.h"

#include "llvm/Analysis/CFG.h"
#include "llvm/IR/DataLayout.h"
#include "llvm/IR/Instruction.h"
#include "llvm/IR/Module.h"
#include "llvm/Support/raw_ostream.h"

using namespace llvm;

namespace shaderjit {

unsigned CacheLayout::bytesPerPixel() const {
  unsigned N = 0;
  for (const CachePlane &P : Planes)
    N += P.ElemBytes;
  return N;
}

void CacheLayout::print(raw_ostream &OS) const {
  OS << "cache: " << Planes.size() << " slots, " << bytesPerPixel()
     << " bytes per pixel\n";
  for (unsigned K = 0; K < Planes.size(); ++K) {
    OS << "  slot " << K << " (" << Planes[K].ElemBytes << " bytes):";
    for (const Instruction *V : Planes[K].Values) {
      OS << " ";
      V->printAsOperand(OS, /*PrintType=*/true);
    }
    OS << "\n";
  }
}

CacheLayout computeCacheLayout(const CachingInfo &CI) {
  CacheLayout L;
  SmallVector<Instruction *, 16> Values(CI.cacheValues().begin(),
                                        CI.cacheValues().end());
  if (Values.empty())
    return L;
  auto Bytes = [](Instruction *V) { return cacheElementBytes(*V); };
  std::stable_sort(Values.begin(), Values.end(),
                   [&](auto *A, auto *B) { return Bytes(A) > Bytes(B); });
  auto Exclusive = [&](Instruction *A, Instruction *B) {
    BasicBlock *BA = CI.storeBlock(A), *BB = CI.storeBlock(B);
    return BA != BB && !isPotentiallyReachable(BA, BB) &&
           !isPotentiallyReachable(BB, BA);
  };
  for (Instruction *V : Values) {
    unsigned Size = Bytes(V);
    unsigned Chosen = L.Planes.size();
    for (unsigned K = 0; K < L.Planes.size(); ++K) {
      if (L.Planes[K].ElemBytes != Size)
        continue;
      if (llvm::all_of(L.Planes[K].Values,
                       [&](Instruction *W) { return Exclusive(V, W); })) {
        Chosen = K;
        break;
      }
    }
    if (Chosen == L.Planes.size())
      L.Planes.push_back({Size, {}});
    L.Planes[Chosen].Values.push_back(V);
    L.PlaneOf[V] = Chosen;
  }
  return L;
}

} // namespace shaderjit
