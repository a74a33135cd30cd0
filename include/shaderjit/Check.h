//===- shaderjit/Check.h - The specialization invariant, checked -*- C++
//-*-===//
///
/// \file
/// The invariant every specialization keeps: the loader's frame at the
/// values it ran with, and each reader update after it, equal the
/// unspecialized shader's colours at the same values. In exact mode equal
/// means bit for bit; in fast mode (or with reassociation) the check reports
/// how far apart they are. `shaderjit verify`, the benchmark, the fuzzer and
/// the tests all check through here.
///
//===----------------------------------------------------------------------===//
#ifndef SHADERJIT_CHECK_H
#define SHADERJIT_CHECK_H

#include "shaderjit/Engine.h"

#include <cstdint>
#include <vector>

namespace shaderjit {

/// How one span's colours differ from the expected ones.
struct PlaneDifference {
  size_t Pixels = 0;    ///< pixels compared
  size_t Differing = 0; ///< pixels with a channel whose bits differ
  /// Every differing channel is a NaN on both sides (a payload or sign
  /// difference only).
  bool NaNOnly = true;
  /// The first differing pixel (index in the span) and its colours.
  size_t First = SIZE_MAX;
  double Want[3] = {0, 0, 0}, Got[3] = {0, 0, 0};
  /// The largest difference of a channel: absolute, and in units in the
  /// last place of the planes' type. Infinite where one side is a NaN and
  /// the other is not.
  double MaxAbsError = 0, MaxUlpError = 0;

  bool exact() const { return Differing == 0; }
  /// Adds Other's counts and keeps the larger errors; the first difference
  /// stays the earlier one's.
  void add(const PlaneDifference &Other);
};

/// Compares two colour planes of one span (both float or both double).
PlaneDifference comparePlanes(const ColourPlanes &Want,
                              const ColourPlanes &Got);

/// One run of the invariant on a span: the loader at Loaded, then the
/// reader at each of Moves in turn (in place, as a session does), each
/// frame against the original at the same values.
struct SpecializationCheck {
  PlaneDifference Loader;
  std::vector<PlaneDifference> Readers; ///< one per move
  /// The loader's and every reader's differences together.
  PlaneDifference total() const;
  bool exact() const { return total().exact(); }
};

/// Runs the check for one object's span. Loaded and each move are the
/// shader's control parameter values (Moves may differ from Loaded only in
/// Sp's parameter set). Both kernels must write the same output type. An
/// error names the kernel that failed.
Result<SpecializationCheck>
checkSpecialization(const Specialization &Sp, const OriginalKernel &Original,
                    const PixelSpan &Span, const ObjectGeometry &Geometry,
                    const std::vector<double> &Loaded,
                    const std::vector<std::vector<double>> &Moves);

} // namespace shaderjit

#endif // SHADERJIT_CHECK_H
