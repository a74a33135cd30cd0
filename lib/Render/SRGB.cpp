//===- SRGB.cpp - Linear float to 8-bit sRGB ------------------------------===//
///
/// \file
/// encodeSRGB is the one definition of the transfer curve that PNGs and the
/// viewer's frames use. SRGBEncoder is the same function without the pow,
/// for whole frames: floats are cut into 65536 buckets by their upper 16
/// bits (in (0, 1), 128 mantissa steps of one binade each, finer than the
/// distance between two codes anywhere on the curve), and each bucket holds
/// its first code and where in the bucket the first float with the next one
/// is. The thresholds are found by bisection on encodeSRGB itself, so the
/// table agrees with it wherever the curve is monotonic; a bucket where it
/// is not (or that spans two steps) calls encodeSRGB.
///
//===----------------------------------------------------------------------===//

#include "shaderjit/Image.h"

#include <cmath>
#include <cstring>

namespace shaderjit {

uint8_t encodeSRGB(float V) {
  if (!(V > 0))
    return 0;
  if (V >= 1)
    return 255;
  double E = V <= 0.0031308 ? 12.92 * V : 1.055 * std::pow(V, 1 / 2.4) - 0.055;
  return uint8_t(std::lround(E * 255));
}

namespace {
uint8_t encodeBits(uint32_t U) {
  float V;
  std::memcpy(&V, &U, 4);
  return encodeSRGB(V);
}
} // namespace

const SRGBEncoder &SRGBEncoder::get() {
  static const SRGBEncoder Table;
  return Table;
}

SRGBEncoder::SRGBEncoder() : Buckets(1 << 16) {
  for (uint32_t B = 0; B < (1u << 16); ++B) {
    uint32_t First = B << 16, Last = First | 0xFFFF;
    uint8_t Lo = encodeBits(First), Hi = encodeBits(Last);
    Bucket &E = Buckets[B];
    E.Base = Lo;
    if (Hi == Lo)
      continue;
    // Only the bucket of +inf holds two runs that are not one step apart
    // (+inf, then NaNs), and a few near 0 may; those take the slow path.
    if (Hi != Lo + 1) {
      E.Exact = true;
      continue;
    }
    uint32_t L = First, H = Last; // encodeBits(L) == Lo, encodeBits(H) == Hi
    while (H - L > 1) {
      uint32_t M = L + (H - L) / 2;
      uint8_t C = encodeBits(M);
      if (C != Lo && C != Hi) {
        E.Exact = true;
        break;
      }
      (C == Hi ? H : L) = M;
    }
    E.Threshold = H & 0xFFFF;
  }
  // A sampled cross-check: any disagreement (a non-monotonic bucket) sends
  // that bucket to encodeSRGB.
  for (uint64_t U = 0; U < (1ull << 32); U += 7919) {
    uint32_t Bits = uint32_t(U);
    if (code(Bits) != encodeBits(Bits))
      Buckets[Bits >> 16].Exact = true;
  }
}

} // namespace shaderjit
