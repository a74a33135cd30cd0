//===- shaderjit/Image.h - Image and G-buffer files -------------*- C++ -*-===//
///
/// \file
/// Image and G-buffer I/O through OpenImageIO: RGB images out as PNG (8-bit,
/// sRGB encoded) or OpenEXR (float); the G-buffer as one multi-channel EXR
/// with the per-object matrices in its header (docs/gbuffer.md).
///
//===----------------------------------------------------------------------===//
#ifndef SHADERJIT_IMAGE_H
#define SHADERJIT_IMAGE_H

#include "shaderjit/Diagnostic.h"
#include "shaderjit/GBuffer.h"

#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

namespace shaderjit {

/// A linear RGB float image, row-major, three floats per pixel.
struct Image {
  int Width = 0;
  int Height = 0;
  std::vector<float> RGB;

  Image() = default;
  Image(int W, int H) : Width(W), Height(H), RGB(size_t(W) * H * 3, 0.0f) {}
};

/// The 8-bit sRGB code of a linear value, as writeImage writes a PNG: NaN and
/// values up to 0 give 0, values from 1 up give 255, the sRGB curve between,
/// rounded to nearest.
uint8_t encodeSRGB(float Linear);

/// encodeSRGB through a table (512 KiB, built once on first use), for
/// encoding whole frames: the same code for every float, without the pow.
/// The lookup is inline: it runs three times per pixel of every frame.
class SRGBEncoder {
public:
  static const SRGBEncoder &get();

  uint8_t operator()(float Linear) const {
    uint32_t U;
    std::memcpy(&U, &Linear, 4);
    return code(U);
  }

private:
  SRGBEncoder();
  uint8_t code(uint32_t Bits) const {
    const Bucket &E = Buckets[Bits >> 16];
    if (__builtin_expect(E.Exact, 0)) {
      float V;
      std::memcpy(&V, &Bits, 4);
      return encodeSRGB(V);
    }
    return uint8_t(E.Base + ((Bits & 0xFFFF) >= E.Threshold));
  }

  struct Bucket {
    /// The low 16 bits of the first float with code Base + 1; 0x10000,
    /// which none has, in a bucket of one code.
    uint32_t Threshold = 0x10000;
    uint8_t Base = 0;
    bool Exact = false; ///< the table cannot say: call encodeSRGB
  };
  std::vector<Bucket> Buckets;
};

/// Writes by extension: .png (8-bit sRGB), .exr (float), anything else OIIO
/// knows as 8-bit.
Status writeImage(const std::string &Path, const Image &Img);
Result<Image> readImage(const std::string &Path);

/// Writes the G-buffer as one EXR: channels depth, N.X, N.Y, N.Z (float),
/// objectId (uint), and the per-object geometry in the header.
Status writeGBuffer(const std::string &Path, const GBuffer &G);
/// Reads a G-buffer written by writeGBuffer, or imports one from passes named
/// as common renderers name them (docs/gbuffer.md).
Result<GBuffer> readGBuffer(const std::string &Path);

} // namespace shaderjit

#endif // SHADERJIT_IMAGE_H
