//===- Transforms/CacheLayout.h - Per-pixel cache slots ---------*- C++ -*-===//
///
/// \file
/// Assigns the cached values of a specialization to structure-of-arrays
/// planes: one plane per slot, one element per pixel. Values that are never
/// stored on the same execution path share a plane (the paper's section
/// 3.4); booleans take one byte.
///
//===----------------------------------------------------------------------===//
#ifndef SHADERJIT_TRANSFORMS_CACHELAYOUT_H
#define SHADERJIT_TRANSFORMS_CACHELAYOUT_H

#include "llvm/ADT/DenseMap.h"
#include "llvm/ADT/SmallVector.h"

namespace llvm {
class Instruction;
class Type;
class raw_ostream;
} // namespace llvm

namespace shaderjit {

class CachingInfo;

struct CachePlane {
  unsigned ElemBytes = 0;
  llvm::SmallVector<llvm::Instruction *, 2> Values;
};

struct CacheLayout {
  llvm::SmallVector<CachePlane, 8> Planes;
  llvm::DenseMap<const llvm::Instruction *, unsigned> PlaneOf;

  unsigned bytesPerPixel() const;
  void print(llvm::raw_ostream &OS) const;
};

/// Greedy interval-free colouring: largest elements first, each value into
/// the first plane of its element size whose members are all on paths
/// exclusive with it (neither store block reaches the other).
CacheLayout computeCacheLayout(const CachingInfo &CI);

} // namespace shaderjit

#endif
