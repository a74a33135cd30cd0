//===- Reducer.h - Delta reduction of failing shaders -----------*- C++ -*-===//
///
/// \file
/// Minimizes a shader that fails a test: removes whole blocks, then block
/// structure (keeping bodies), then lines by ddmin (Zeller and Hildebrandt,
/// "Simplifying and Isolating Failure-Inducing Input", 2002), repeating while
/// anything goes, as long as the predicate still holds. Pragmas and the
/// shader's signature line are never removed, so the parameter list, and
/// with it the test case, stays valid. A candidate in which a while or do
/// loop lost its step (`wN = wN + 1;` as a direct statement of its body,
/// ShaderGenerator.cpp) is refused before the predicate sees it, since it
/// might not terminate.
///
//===----------------------------------------------------------------------===//
#ifndef SHADERJIT_FUZZ_REDUCER_H
#define SHADERJIT_FUZZ_REDUCER_H

#include <functional>
#include <string>
#include <vector>

namespace shaderjit {
namespace fuzz {

struct ReduceOptions {
  /// Give up after this many predicate runs (the result so far is kept).
  unsigned MaxTests = 4000;
  /// ... or after this many seconds.
  double MaxSeconds = 300;
};

struct ReduceStats {
  unsigned Tests = 0;   ///< predicate runs
  unsigned Refused = 0; ///< candidates refused as possibly non-terminating
  unsigned LinesBefore = 0, LinesAfter = 0;
  double Seconds = 0;
};

/// Splits into lines (without the newlines).
std::vector<std::string> splitLines(const std::string &Text);

/// Whether every while/do loop of Lines still has its step as a direct
/// statement of its body, and braces balance.
bool loopsTerminate(const std::vector<std::string> &Lines);

/// The smallest Source (by the strategy above) for which StillFails holds;
/// StillFails(Source) must hold on entry.
std::string
reduceSource(const std::string &Source,
             const std::function<bool(const std::string &)> &StillFails,
             const ReduceOptions &Options = {}, ReduceStats *Stats = nullptr);

} // namespace fuzz
} // namespace shaderjit

#endif // SHADERJIT_FUZZ_REDUCER_H
