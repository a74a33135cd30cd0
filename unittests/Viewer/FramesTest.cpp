//===- FramesTest.cpp - The viewer's frame encoder ------------------------===//

#include "Frames.h"

#include <gtest/gtest.h>
#include <turbojpeg.h>

#include <cmath>
#include <cstring>
#include <random>

using namespace shaderjit;
using namespace shaderjit::viewer;

namespace {

/// A noisy linear image (texture-like detail, values outside [0, 1] too).
Image noisy(int W, int H, unsigned Seed) {
  Image Img(W, H);
  std::mt19937 R(Seed);
  std::uniform_real_distribution<float> U(-0.05f, 1.1f);
  for (float &V : Img.RGB)
    V = U(R);
  return Img;
}

uint32_t headerLength(const std::string &Body) {
  uint32_t N;
  std::memcpy(&N, Body.data(), 4); // little-endian
  return N;
}

nlohmann::json header(const std::string &Body) {
  uint32_t N = headerLength(Body);
  return nlohmann::json::parse(Body.substr(Body.size() - N));
}

/// Places the pixels of an object frame (after its 4-byte prefix) into
/// Out (RGB per object pixel), as the page does.
void place(const std::string &Pixels, const char *Format, size_t Count,
           std::vector<uint8_t> &Out) {
  const auto *P = reinterpret_cast<const uint8_t *>(Pixels.data());
  if (std::string(Format) == "rgb8-object") {
    ASSERT_EQ(Pixels.size(), Count * 3);
    std::memcpy(Out.data(), P, Count * 3);
    return;
  }
  size_t MaskBytes = (Count + 7) / 8, J = MaskBytes;
  for (size_t K = 0; K < Count; ++K)
    if (P[K >> 3] & (1u << (K & 7))) {
      std::memcpy(&Out[K * 3], P + J, 3);
      J += 3;
    }
  EXPECT_EQ(J, Pixels.size());
}

std::vector<uint8_t> expectedRGB(const Image &Img,
                                 const std::vector<uint32_t> &Indices) {
  std::vector<uint8_t> Out;
  for (uint32_t I : Indices)
    for (int C = 0; C < 3; ++C)
      Out.push_back(encodeSRGB(Img.RGB[size_t(I) * 3 + C]));
  return Out;
}

} // namespace

TEST(Frames, HeaderLengthFirstHeaderLast) {
  std::string Body = beginFrame();
  Body += "PIXELS";
  finishFrame(Body, {{"format", "x"}, {"n", 7}});
  uint32_t N = headerLength(Body);
  EXPECT_EQ(Body.size(), 4 + 6 + N);
  EXPECT_EQ(Body.substr(4, 6), "PIXELS");
  EXPECT_EQ(header(Body)["n"], 7);
}

TEST(Frames, WholeImageIsOpaqueSRGB) {
  Image Img = noisy(13, 7, 1);
  std::string Body;
  appendRGBA(Img, Body);
  ASSERT_EQ(Body.size(), size_t(13) * 7 * 4);
  for (size_t K = 0; K < size_t(13) * 7; ++K) {
    for (int C = 0; C < 3; ++C)
      ASSERT_EQ(uint8_t(Body[K * 4 + C]), encodeSRGB(Img.RGB[K * 3 + C])) << K;
    ASSERT_EQ(uint8_t(Body[K * 4 + 3]), 255);
  }
}

TEST(Frames, DeltasBuildOnTheFrameThePageHolds) {
  const int W = 300, H = 200;
  Image Img = noisy(W, H, 2);
  // The object: every third pixel, in scan order.
  std::vector<uint32_t> Indices;
  for (uint32_t K = 0; K < uint32_t(W * H); K += 3)
    Indices.push_back(K);
  size_t Count = Indices.size();
  std::vector<uint8_t> Page(Count * 3);

  ExactFrames F;
  EXPECT_EQ(F.seq(), 0u);
  std::string Body;
  auto A = F.append(Img, Indices, /*Have=*/0, /*Seq=*/5, Body);
  EXPECT_STREQ(A.Format, "rgb8-object");
  EXPECT_EQ(A.Changed, Count);
  EXPECT_EQ(F.seq(), 5u);
  place(Body, A.Format, Count, Page);
  EXPECT_EQ(Page, expectedRGB(Img, Indices));

  // A few pixels change: a delta on frame 5 holds only those.
  for (size_t K = 0; K < Count; K += 17)
    Img.RGB[size_t(Indices[K]) * 3 + 1] += 0.25f;
  Body.clear();
  auto B = F.append(Img, Indices, 5, 6, Body);
  EXPECT_STREQ(B.Format, "rgb8-delta");
  EXPECT_GT(B.Changed, 0u);
  EXPECT_LE(B.Changed, (Count + 16) / 17);
  EXPECT_EQ(Body.size(), (Count + 7) / 8 + B.Changed * 3);
  place(Body, B.Format, Count, Page);
  EXPECT_EQ(Page, expectedRGB(Img, Indices));

  // A page that holds another frame gets all the pixels.
  Body.clear();
  EXPECT_STREQ(F.append(Img, Indices, 5, 7, Body).Format, "rgb8-object");
  // So does one after most pixels changed.
  for (float &V : Img.RGB)
    V = V * 0.5f + 0.01f;
  Body.clear();
  auto D = F.append(Img, Indices, 7, 8, Body);
  EXPECT_STREQ(D.Format, "rgb8-object");
  place(Body, D.Format, Count, Page);
  EXPECT_EQ(Page, expectedRGB(Img, Indices));
  // Nothing changed: an empty delta (the mask only).
  Body.clear();
  auto E = F.append(Img, Indices, 8, 9, Body);
  EXPECT_STREQ(E.Format, "rgb8-delta");
  EXPECT_EQ(E.Changed, 0u);
  // Forgotten: whole again.
  F.clear();
  Body.clear();
  EXPECT_STREQ(F.append(Img, Indices, 9, 10, Body).Format, "rgb8-object");
}

TEST(Frames, PreviewsAreJPEGsOfTheRectangle) {
  const int W = 200, H = 120;
  // A smooth image, so that the JPEG is close.
  Image Img(W, H);
  for (int J = 0; J < H; ++J)
    for (int I = 0; I < W; ++I)
      for (int C = 0; C < 3; ++C)
        Img.RGB[(size_t(J) * W + I) * 3 + C] =
            0.5f + 0.4f * std::sin(I * 0.05f + C) * std::cos(J * 0.04f);
  Rect R{10, 20, 151, 77};
  PreviewEncoder P;
  tjhandle D = tjInitDecompress();
  for (int Scale : {1, 2}) {
    std::string Body = "xx";
    size_t Size = P.append(Img, R, PreviewMaxQuality, Scale, Body);
    ASSERT_EQ(Body.size(), 2 + Size);
    const auto *Jpeg = reinterpret_cast<const unsigned char *>(Body.data() + 2);
    EXPECT_EQ(Jpeg[0], 0xFF);
    EXPECT_EQ(Jpeg[1], 0xD8);
    int JW = 0, JH = 0, Sub = 0, Space = 0;
    ASSERT_EQ(tjDecompressHeader3(D, Jpeg, Size, &JW, &JH, &Sub, &Space), 0);
    EXPECT_EQ(JW, (R.W + Scale - 1) / Scale);
    EXPECT_EQ(JH, (R.H + Scale - 1) / Scale);
    EXPECT_EQ(Sub, TJSAMP_420);
    std::vector<unsigned char> Out(size_t(JW) * JH * 3);
    ASSERT_EQ(tjDecompress2(D, Jpeg, Size, Out.data(), JW, 0, JH, TJPF_RGB, 0),
              0);
    // Close to the exact pixels (a block's mean at Scale 2).
    double Err = 0;
    for (int J = 0; J < JH; ++J)
      for (int I = 0; I < JW; ++I)
        for (int C = 0; C < 3; ++C) {
          int X = R.X + I * Scale, Y = R.Y + J * Scale;
          Err +=
              std::abs(int(Out[(size_t(J) * JW + I) * 3 + C]) -
                       int(encodeSRGB(Img.RGB[(size_t(Y) * W + X) * 3 + C])));
        }
    EXPECT_LT(Err / (double(JW) * JH * 3), 3.0) << "scale " << Scale;
  }
  tjDestroy(D);
  // Lower quality, fewer bytes, on detail.
  Image N = noisy(W, H, 3);
  std::string Lo, Hi;
  P.append(N, R, PreviewMinQuality, 1, Lo);
  P.append(N, R, PreviewMaxQuality, 1, Hi);
  EXPECT_LT(Lo.size() * 2, Hi.size());
}
