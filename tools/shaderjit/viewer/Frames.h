//===- Frames.h - The viewer's binary frames --------------------*- C++ -*-===//
///
/// \file
/// A frame is a little-endian u32 header length N, the pixels, then N bytes
/// of JSON header (last, so that the header can time the encoding). Exact
/// pixels are the linear image encoded to 8-bit sRGB exactly as writeImage
/// encodes a PNG (SRGBEncoder, the table form of encodeSRGB):
///  - "rgba8": the whole image, row by row;
///  - "rgb8-object": an object's pixels in scan order, RGB;
///  - "rgb8-delta": a bit per object pixel, then the RGB of the pixels whose
///    8-bit colour changed since the frame the page holds.
/// A preview ("jpeg") is a lossy JPEG of a rectangle, for drags over a slow
/// link; it is never what a delta builds on.
///
//===----------------------------------------------------------------------===//
#ifndef SHADERJIT_VIEWER_FRAMES_H
#define SHADERJIT_VIEWER_FRAMES_H

#include "shaderjit/Image.h"

#include <nlohmann/json.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace shaderjit {
namespace viewer {

struct Rect {
  int X = 0, Y = 0, W = 0, H = 0;
};

/// A frame's body so far: room for the header length; pixels follow.
inline std::string beginFrame() { return std::string(4, '\0'); }
/// Appends the JSON header to a body from beginFrame and writes its length.
void finishFrame(std::string &Body, const nlohmann::json &Header);

/// Appends the whole image as opaque RGBA ("rgba8").
void appendRGBA(const Image &Img, std::string &Body);

/// The 8-bit pixels of the last exact frame of one object a page was sent:
/// what a delta is relative to.
class ExactFrames {
public:
  struct Written {
    const char *Format; ///< "rgb8-object" or "rgb8-delta"
    size_t Changed;     ///< pixels whose RGB the body holds
  };
  /// Appends the pixels Indices (in scan order) of Img to Body: when the
  /// page holds the frame last sent (Have == seq()) and most pixels kept
  /// their colour, only those that changed ("rgb8-delta", relative to
  /// seq()); else all ("rgb8-object"). They become the frame last sent,
  /// numbered Seq.
  Written append(const Image &Img, const std::vector<uint32_t> &Indices,
                 uint64_t Have, uint64_t Seq, std::string &Body);
  /// The seq of the frame last sent; 0 when none.
  uint64_t seq() const { return SentSeq; }
  /// Forgets the frame last sent (the next one is whole).
  void clear();

private:
  std::vector<uint8_t> Sent, Scratch;
  uint64_t SentSeq = 0;
};

/// The JPEG qualities a preview may ask for: below the floor, the texture's
/// edges and the object's silhouette blur into blocks. A preview may also
/// have half the resolution (Scale 2: each of its pixels the mean of 2x2).
constexpr int PreviewMinQuality = 30, PreviewMaxQuality = 90,
              PreviewMaxScale = 2;

/// Encodes previews: a rectangle of the image as a baseline JPEG (4:2:0).
class PreviewEncoder {
public:
  PreviewEncoder();
  ~PreviewEncoder();
  PreviewEncoder(const PreviewEncoder &) = delete;
  PreviewEncoder &operator=(const PreviewEncoder &) = delete;

  /// Appends the rectangle R of Img (inside it, not empty) as a JPEG of
  /// Quality (PreviewMinQuality to PreviewMaxQuality) and 1/Scale of its
  /// resolution (ceil(R.W / Scale) x ceil(R.H / Scale)) to Body; returns
  /// its size in bytes.
  size_t append(const Image &Img, Rect R, int Quality, int Scale,
                std::string &Body);

private:
  void *Handle; ///< TurboJPEG's compressor
  std::vector<uint8_t> RGB;
};

} // namespace viewer
} // namespace shaderjit

#endif
