//===- Frames.cpp - The viewer's binary frames ----------------------------===//

#include "Frames.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <turbojpeg.h>

#include <algorithm>
#include <cstring>
#include <new>
#include <stdexcept>

namespace shaderjit {
namespace viewer {

void finishFrame(std::string &Body, const nlohmann::json &Header) {
  std::string H = Header.dump();
  uint32_t N = uint32_t(H.size());
  for (int K = 0; K < 4; ++K)
    Body[K] = char((N >> (8 * K)) & 0xFF);
  Body += H;
}

namespace {

/// Encodes the pixels Indices[Begin, End) of Img as RGB (3 bytes each) at
/// Out + 3 * Begin.
void encodeRGB(const Image &Img, const std::vector<uint32_t> &Indices,
               size_t Begin, size_t End, uint8_t *Out) {
  const SRGBEncoder &Enc = SRGBEncoder::get();
  for (size_t K = Begin; K != End; ++K) {
    const float *Px = &Img.RGB[size_t(Indices[K]) * 3];
    uint8_t *O = Out + K * 3;
    O[0] = Enc(Px[0]);
    O[1] = Enc(Px[1]);
    O[2] = Enc(Px[2]);
  }
}

} // namespace

void appendRGBA(const Image &Img, std::string &Body) {
  const SRGBEncoder &Enc = SRGBEncoder::get();
  size_t N = size_t(Img.Width) * Img.Height, At = Body.size();
  Body.resize(At + N * 4);
  char *Out = &Body[At];
  tbb::parallel_for(tbb::blocked_range<size_t>(0, N, 32768),
                    [&](const tbb::blocked_range<size_t> &R) {
                      for (size_t K = R.begin(); K != R.end(); ++K) {
                        const float *Px = &Img.RGB[K * 3];
                        uint32_t P = uint32_t(Enc(Px[0])) |
                                     uint32_t(Enc(Px[1])) << 8 |
                                     uint32_t(Enc(Px[2])) << 16 | 0xFF000000u;
                        std::memcpy(Out + K * 4, &P, 4); // little-endian
                      }
                    });
}

void ExactFrames::clear() {
  Sent.clear();
  SentSeq = 0;
}

ExactFrames::Written ExactFrames::append(const Image &Img,
                                         const std::vector<uint32_t> &Indices,
                                         uint64_t Have, uint64_t Seq,
                                         std::string &Body) {
  size_t Count = Indices.size(), At = Body.size();
  std::vector<uint8_t> &Now = Scratch;
  Now.resize(Count * 3);
  Written W{"rgb8-object", Count};
  bool Delta = Have != 0 && Have == SentSeq && Sent.size() == Now.size();
  if (Delta) {
    // One pass encodes, compares with the frame last sent and sets the mask
    // bits, in chunks of 8 * 4096 pixels (each owns its mask bytes) that
    // count their changed pixels; a second places those.
    constexpr size_t Chunk = 8 * 4096;
    size_t Chunks = (Count + Chunk - 1) / Chunk, MaskBytes = (Count + 7) / 8;
    std::vector<size_t> Counts(Chunks + 1, 0);
    Body.reserve(At + MaskBytes + Count * 3 + 4096);
    Body.resize(At + MaskBytes);
    uint8_t *Mask = reinterpret_cast<uint8_t *>(&Body[At]);
    tbb::parallel_for(size_t(0), Chunks, [&](size_t C) {
      size_t Begin = C * Chunk, End = std::min(Count, Begin + Chunk), N = 0;
      encodeRGB(Img, Indices, Begin, End, Now.data());
      for (size_t K = Begin; K < End; ++K) {
        const uint8_t *A = &Now[K * 3], *B = &Sent[K * 3];
        if ((A[0] ^ B[0]) | (A[1] ^ B[1]) | (A[2] ^ B[2])) {
          Mask[K >> 3] = uint8_t(Mask[K >> 3] | (1u << (K & 7)));
          ++N;
        }
      }
      Counts[C + 1] = N;
    });
    for (size_t C = 0; C < Chunks; ++C)
      Counts[C + 1] += Counts[C];
    size_t Changed = Counts[Chunks];
    // Worth it unless most pixels changed.
    Delta = MaskBytes + Changed * 3 < Count * 3 * 9 / 10;
    if (Delta) {
      Body.resize(At + MaskBytes + Changed * 3);
      Mask = reinterpret_cast<uint8_t *>(&Body[At]);
      char *Pix = &Body[At + MaskBytes];
      tbb::parallel_for(size_t(0), Chunks, [&](size_t C) {
        char *Out = Pix + Counts[C] * 3;
        for (size_t K = C * Chunk, E = std::min(Count, K + Chunk); K < E; ++K)
          if (Mask[K >> 3] & (1u << (K & 7))) {
            std::memcpy(Out, &Now[K * 3], 3);
            Out += 3;
          }
      });
      W = {"rgb8-delta", Changed};
    } else {
      Body.resize(At);
    }
  } else {
    tbb::parallel_for(tbb::blocked_range<size_t>(0, Count, 32768),
                      [&](const tbb::blocked_range<size_t> &B) {
                        encodeRGB(Img, Indices, B.begin(), B.end(), Now.data());
                      });
  }
  if (!Delta) {
    Body.reserve(At + Now.size() + 4096);
    Body.append(reinterpret_cast<const char *>(Now.data()), Now.size());
  }
  std::swap(Sent, Now);
  SentSeq = Seq;
  return W;
}

PreviewEncoder::PreviewEncoder() : Handle(tjInitCompress()) {
  if (!Handle)
    throw std::bad_alloc();
}

PreviewEncoder::~PreviewEncoder() { tjDestroy(Handle); }

size_t PreviewEncoder::append(const Image &Img, Rect R, int Quality, int Scale,
                              std::string &Body) {
  const SRGBEncoder &Enc = SRGBEncoder::get();
  Scale = std::clamp(Scale, 1, PreviewMaxScale);
  int W = (R.W + Scale - 1) / Scale, H = (R.H + Scale - 1) / Scale;
  RGB.resize(size_t(W) * H * 3);
  auto EncodeRow = [&](int J) {
    uint8_t *Out = &RGB[size_t(J) * W * 3];
    if (Scale == 1) {
      const float *In = &Img.RGB[(size_t(R.Y + J) * Img.Width + R.X) * 3];
      for (size_t K = 0, N = size_t(W) * 3; K != N; ++K)
        Out[K] = Enc(In[K]);
      return;
    }
    // The mean of the block's pixels inside R, in linear light.
    int Y0 = R.Y + J * Scale, Y1 = std::min(Y0 + Scale, R.Y + R.H);
    for (int I = 0; I < W; ++I) {
      int X0 = R.X + I * Scale, X1 = std::min(X0 + Scale, R.X + R.W);
      float Sum[3] = {0, 0, 0};
      for (int Y = Y0; Y < Y1; ++Y)
        for (int X = X0; X < X1; ++X)
          for (int C = 0; C < 3; ++C)
            Sum[C] += Img.RGB[(size_t(Y) * Img.Width + X) * 3 + C];
      float Inv = 1.0f / float((Y1 - Y0) * (X1 - X0));
      for (int C = 0; C < 3; ++C)
        Out[I * 3 + C] = Enc(Sum[C] * Inv);
    }
  };
  tbb::parallel_for(tbb::blocked_range<int>(0, H, 8),
                    [&](const tbb::blocked_range<int> &Rows) {
                      for (int J = Rows.begin(); J != Rows.end(); ++J)
                        EncodeRow(J);
                    });
  unsigned char *Jpeg = nullptr;
  unsigned long Size = 0;
  int Q = std::clamp(Quality, PreviewMinQuality, PreviewMaxQuality);
  if (tjCompress2(Handle, RGB.data(), W, 0, H, TJPF_RGB, &Jpeg, &Size,
                  TJSAMP_420, Q, TJFLAG_FASTDCT) != 0) {
    tjFree(Jpeg);
    throw std::runtime_error(std::string("JPEG encoding failed: ") +
                             tjGetErrorStr2(Handle));
  }
  Body.append(reinterpret_cast<const char *>(Jpeg), Size);
  tjFree(Jpeg);
  return Size;
}

} // namespace viewer
} // namespace shaderjit
