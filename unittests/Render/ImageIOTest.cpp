//===- ImageIOTest.cpp - Image and G-buffer file tests --------------------===//
///
/// \file
/// PNG/EXR images, the G-buffer EXR round trip (bit-exact planes, surface
/// coordinates included, exact header matrices, the channel layout seen by
/// OIIO, files from before the surface coordinates), importing foreign EXRs
/// the tests write themselves with OIIO (UV passes by their usual names),
/// and the diagnostics of bad files.
///
//===----------------------------------------------------------------------===//

#include "RenderTestUtil.h"

#include "shaderjit/Image.h"
#include "shaderjit/Scene.h"

#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <functional>
#include <set>

using namespace shaderjit;
using namespace shaderjit::testing;

namespace {

double srgbEncode(double V) {
  V = std::min(1.0, std::max(0.0, V));
  return V <= 0.0031308 ? 12.92 * V : 1.055 * std::pow(V, 1 / 2.4) - 0.055;
}
double srgbDecode(double E) {
  return E <= 0.04045 ? E / 12.92 : std::pow((E + 0.055) / 1.055, 2.4);
}

template <typename Vector> bool bitEqual(const Vector &A, const Vector &B) {
  return A.size() == B.size() &&
         std::memcmp(A.data(), B.data(),
                     A.size() * sizeof(typename Vector::value_type)) == 0;
}

Image testImage() {
  Image Img(4, 3);
  const float Values[] = {0.0f, 0.5f, 1.0f, 2.0f, -1.0f, 0.001f, 0.2f, 0.9f};
  for (size_t K = 0; K < Img.RGB.size(); ++K)
    Img.RGB[K] = Values[K % 8] * (K % 3 == 1 ? 0.75f : 1.0f);
  return Img;
}

TEST(ImageIOTest, PngIsEightBitSRGB) {
  TempDir T;
  Image Img = testImage();
  Img.RGB[0] = 0.5f;
  std::string Path = T.file("img.png");
  Status S = writeImage(Path, Img);
  ASSERT_TRUE(bool(S)) << S.message();

  auto In = OIIO::ImageInput::open(Path);
  ASSERT_TRUE(In);
  EXPECT_EQ(In->spec().format, OIIO::TypeDesc::UINT8);
  EXPECT_EQ(In->spec().nchannels, 3);
  std::vector<uint8_t> Bytes(Img.RGB.size());
  ASSERT_TRUE(In->read_image(0, 0, 0, 3, OIIO::TypeDesc::UINT8, Bytes.data()));
  EXPECT_EQ(Bytes[0], 188) << "linear 0.5 is sRGB 188";
  EXPECT_EQ(Bytes[3], 255) << "2.0 clamps";
  EXPECT_EQ(Bytes[4], 0) << "negative clamps";
  In->close();

  Result<Image> R = readImage(Path);
  ASSERT_TRUE(bool(R)) << R.message();
  ASSERT_EQ(R->Width, 4);
  ASSERT_EQ(R->Height, 3);
  for (size_t K = 0; K < Img.RGB.size(); ++K) {
    double Q = std::round(srgbEncode(Img.RGB[K]) * 255) / 255;
    EXPECT_NEAR(R->RGB[K], srgbDecode(Q), 1e-6) << K;
  }
}

TEST(ImageIOTest, SRGBEncoderIsEncodeSRGB) {
  const SRGBEncoder &Enc = SRGBEncoder::get();
  auto Check = [&](uint32_t Bits) {
    float V;
    std::memcpy(&V, &Bits, 4);
    ASSERT_EQ(Enc(V), encodeSRGB(V)) << std::hexfloat << V;
  };
  // Every bucket, each at a different offset.
  for (uint64_t U = 0; U < (1ull << 32); U += 65537)
    Check(uint32_t(U));
  // Both sides of every step of the curve: the first float of each code,
  // found by bisection on encodeSRGB, and 64 floats either side.
  uint32_t One = 0x3F800000;
  for (int Code = 1; Code <= 255; ++Code) {
    uint32_t L = 0, H = One; // encodeSRGB below Code at L, not at H
    while (H - L > 1) {
      uint32_t M = L + (H - L) / 2;
      float V;
      std::memcpy(&V, &M, 4);
      (encodeSRGB(V) >= Code ? H : L) = M;
    }
    for (uint32_t B = H - 64; B <= H + 64; ++B)
      Check(B);
  }
  for (float V : {0.0f, -0.0f, 1.0f, std::nextafter(1.0f, 0.0f), 1e-45f, -1.0f,
                  INFINITY, -INFINITY, NAN})
    EXPECT_EQ(Enc(V), encodeSRGB(V)) << V;
  EXPECT_EQ(encodeSRGB(0.5f), 188);
  EXPECT_EQ(encodeSRGB(NAN), 0);
  EXPECT_EQ(encodeSRGB(INFINITY), 255);
}

TEST(ImageIOTest, ExrIsExactFloat) {
  TempDir T;
  Image Img = testImage();
  std::string Path = T.file("img.exr");
  ASSERT_TRUE(bool(writeImage(Path, Img)));
  Result<Image> R = readImage(Path);
  ASSERT_TRUE(bool(R)) << R.message();
  EXPECT_TRUE(bitEqual(R->RGB, Img.RGB));
}

TEST(ImageIOTest, ImageErrorsNameTheFile) {
  TempDir T;
  std::string Bad = T.file("no/such/folder/img.png");
  Status S = writeImage(Bad, testImage());
  ASSERT_FALSE(bool(S));
  EXPECT_EQ(S.diagnostics()[0].File, Bad);

  std::string Unknown = T.file("img.notaformat");
  S = writeImage(Unknown, testImage());
  ASSERT_FALSE(bool(S));
  EXPECT_EQ(S.diagnostics()[0].File, Unknown);

  Image Broken(2, 2);
  Broken.RGB.resize(5);
  S = writeImage(T.file("broken.png"), Broken);
  ASSERT_FALSE(bool(S));
  EXPECT_TRUE(mentions(S.diagnostics(), "does not match its size"));

  std::string Missing = T.file("missing.png");
  Result<Image> R = readImage(Missing);
  ASSERT_FALSE(bool(R));
  EXPECT_EQ(R.diagnostics()[0].File, Missing);

  std::string Garbage = T.write("garbage.png", "this is not a png");
  R = readImage(Garbage);
  ASSERT_FALSE(bool(R));
  EXPECT_EQ(R.diagnostics()[0].File, Garbage);
}

GBuffer renderedGBuffer(int W = 64, int H = 48) {
  Result<GBuffer> G = renderGBuffer(defaultScene(), W, H);
  EXPECT_TRUE(bool(G)) << G.message();
  return G.take();
}

TEST(ImageIOTest, GBufferRoundTripIsExact) {
  TempDir T;
  GBuffer G = renderedGBuffer();
  // Shade transforms that differ from the model transform, and a value that
  // needs all 17 digits.
  G.Objects[2].ShadeInverse[3] = 0.1 + 0.2;
  G.Objects[3].EyePosition.X = 1.0 / 3.0;
  std::string Path = T.file("g.exr");
  Status S = writeGBuffer(Path, G);
  ASSERT_TRUE(bool(S)) << S.message();
  Result<GBuffer> R = readGBuffer(Path);
  ASSERT_TRUE(bool(R)) << R.message();
  EXPECT_EQ(R->Width, G.Width);
  EXPECT_EQ(R->Height, G.Height);
  EXPECT_TRUE(bitEqual(R->ObjectId, G.ObjectId));
  EXPECT_TRUE(bitEqual(R->Depth, G.Depth));
  EXPECT_TRUE(bitEqual(R->NormalX, G.NormalX));
  EXPECT_TRUE(bitEqual(R->NormalY, G.NormalY));
  EXPECT_TRUE(bitEqual(R->NormalZ, G.NormalZ));
  EXPECT_TRUE(bitEqual(R->S, G.S));
  EXPECT_TRUE(bitEqual(R->T, G.T));
  EXPECT_TRUE(bitEqual(R->DsDx, G.DsDx));
  EXPECT_TRUE(bitEqual(R->DsDy, G.DsDy));
  EXPECT_TRUE(bitEqual(R->DtDx, G.DtDx));
  EXPECT_TRUE(bitEqual(R->DtDy, G.DtDy));
  // The planes are not all zero: the round trip is not trivial.
  EXPECT_GT(std::count_if(G.S.begin(), G.S.end(), [](float V) { return V; }),
            long(G.pixelCount() / 2));
  EXPECT_GT(
      std::count_if(G.DtDy.begin(), G.DtDy.end(), [](float V) { return V; }),
      long(G.pixelCount() / 2));
  ASSERT_EQ(R->Objects.size(), G.Objects.size());
  for (size_t K = 0; K < G.Objects.size(); ++K) {
    const ObjectGeometry &A = G.Objects[K], &B = R->Objects[K];
    EXPECT_EQ(A.Name, B.Name);
    EXPECT_EQ(A.EyePosition.X, B.EyePosition.X);
    EXPECT_EQ(A.EyePosition.Y, B.EyePosition.Y);
    EXPECT_EQ(A.EyePosition.Z, B.EyePosition.Z);
    EXPECT_EQ(A.ViewInverse, B.ViewInverse);
    EXPECT_EQ(A.ModelInverse, B.ModelInverse);
    EXPECT_EQ(A.ShadeInverse, B.ShadeInverse);
  }
}

TEST(ImageIOTest, GBufferChannelLayout) {
  TempDir T;
  GBuffer G = renderedGBuffer();
  std::string Path = T.file("g.exr");
  ASSERT_TRUE(bool(writeGBuffer(Path, G)));
  auto In = OIIO::ImageInput::open(Path);
  ASSERT_TRUE(In);
  const OIIO::ImageSpec &Spec = In->spec();
  std::set<std::string> Names(Spec.channelnames.begin(),
                              Spec.channelnames.end());
  EXPECT_EQ(Names, (std::set<std::string>{"depth", "Z", "N.X", "N.Y", "N.Z",
                                          "st.s", "st.t", "dsdx", "dsdy",
                                          "dtdx", "dtdy", "objectId"}));
  int Z = -1, Depth = -1;
  for (int C = 0; C < Spec.nchannels; ++C) {
    const std::string &N = Spec.channelnames[C];
    EXPECT_EQ(Spec.channelformat(C),
              N == "objectId" ? OIIO::TypeDesc::UINT : OIIO::TypeDesc::FLOAT)
        << N;
    if (N == "Z")
      Z = C;
    if (N == "depth")
      Depth = C;
  }
  ASSERT_GE(Z, 0);
  Plane<float> ZPlane(G.pixelCount()), DPlane(G.pixelCount());
  ASSERT_TRUE(
      In->read_image(0, 0, Z, Z + 1, OIIO::TypeDesc::FLOAT, ZPlane.data()));
  ASSERT_TRUE(In->read_image(0, 0, Depth, Depth + 1, OIIO::TypeDesc::FLOAT,
                             DPlane.data()));
  for (size_t P = 0; P < G.pixelCount(); ++P) {
    EXPECT_EQ(DPlane[P], G.Depth[P]);
    EXPECT_EQ(ZPlane[P], float(1.0 / G.Depth[P])) << "Z is the camera distance";
  }
  EXPECT_EQ(Spec.get_int_attribute("shaderjit:objectCount"), 5);
  EXPECT_EQ(Spec.get_string_attribute("shaderjit:object1:name"), "floor");
  const OIIO::ParamValue *M =
      Spec.find_attribute("shaderjit:object1:viewInverse");
  ASSERT_TRUE(M);
  EXPECT_EQ(M->type(),
            OIIO::TypeDesc(OIIO::TypeDesc::DOUBLE, OIIO::TypeDesc::MATRIX44));
  EXPECT_TRUE(Spec.find_attribute("worldToCamera", OIIO::TypeMatrix));
  EXPECT_TRUE(Spec.find_attribute("worldToNDC", OIIO::TypeMatrix));
}

/// Writes a float EXR with the given channels (planes in the same order).
void writeExr(const std::string &Path, int W, int H,
              const std::vector<std::string> &Names,
              const std::vector<const Plane<float> *> &Planes,
              const std::vector<std::pair<std::string, Mat4>> &Matrices) {
  OIIO::ImageSpec Spec(W, H, int(Names.size()), OIIO::TypeDesc::FLOAT);
  Spec.channelnames = Names;
  for (const auto &[Name, M] : Matrices) {
    float F[16];
    for (int K = 0; K < 16; ++K)
      F[K] = float(M[K]);
    Spec.attribute(Name, OIIO::TypeMatrix, F);
  }
  std::vector<float> Data(size_t(W) * H * Names.size());
  for (size_t P = 0; P < size_t(W) * H; ++P)
    for (size_t C = 0; C < Names.size(); ++C)
      Data[P * Names.size() + C] = (*Planes[C])[P];
  auto Out = OIIO::ImageOutput::create(Path);
  ASSERT_TRUE(Out);
  ASSERT_TRUE(Out->open(Path, Spec)) << Out->geterror();
  ASSERT_TRUE(Out->write_image(OIIO::TypeDesc::FLOAT, Data.data()))
      << Out->geterror();
  ASSERT_TRUE(Out->close());
}

/// The standard EXR camera attributes of a camera, computed from
/// docs/gbuffer.md: Imath row-vector matrices, camera space (right, up,
/// forward), NDC (0,0) top-left to (1,1) bottom-right.
std::vector<std::pair<std::string, Mat4>> cameraAttributes(const Camera &Cam,
                                                           int W, int H) {
  TestCamera C(Cam, W, H);
  double E[3] = {double(C.Eye[0]), double(C.Eye[1]), double(C.Eye[2])};
  const long double *Axes[3] = {C.Right, C.Up, C.Fwd};
  Mat4 W2C = identityMatrix();
  for (int R = 0; R < 3; ++R) {
    double T = 0;
    for (int K = 0; K < 3; ++K) {
      W2C[R * 4 + K] = double(Axes[R][K]);
      T -= double(Axes[R][K]) * E[K];
    }
    W2C[R * 4 + 3] = T;
  }
  double A = double(C.A), B = double(C.B), Cc = double(C.C), Ee = double(C.E);
  Mat4 CamToNDC = {1 / (A * W),
                   0,
                   -B / (A * W),
                   0, //
                   0,
                   1 / (Cc * H),
                   -Ee / (Cc * H),
                   0, //
                   0,
                   0,
                   0,
                   1, //
                   0,
                   0,
                   1,
                   0};
  Mat4 W2N = multiply(CamToNDC, W2C);
  auto transpose = [](const Mat4 &M) {
    Mat4 T;
    for (int R = 0; R < 4; ++R)
      for (int K = 0; K < 4; ++K)
        T[K * 4 + R] = M[R * 4 + K];
    return T;
  };
  return {{"worldToCamera", transpose(W2C)}, {"worldToNDC", transpose(W2N)}};
}

/// Imported and original G-buffers show the same pixels; the imported
/// view_inverse (from float attributes) reconstructs the same points.
void expectSameGeometry(const GBuffer &Original, const GBuffer &Imported) {
  ASSERT_EQ(Imported.Width, Original.Width);
  ASSERT_EQ(Imported.Height, Original.Height);
  EXPECT_TRUE(bitEqual(Imported.ObjectId, Original.ObjectId));
  uint32_t MaxId =
      *std::max_element(Original.ObjectId.begin(), Original.ObjectId.end());
  ASSERT_EQ(Imported.Objects.size(), MaxId);
  EXPECT_EQ(Imported.Objects[0].Name, "object1");
  const ObjectGeometry &A = Original.Objects[0], &B = Imported.Objects[0];
  EXPECT_NEAR(B.EyePosition.X, A.EyePosition.X, 1e-5);
  EXPECT_NEAR(B.EyePosition.Y, A.EyePosition.Y, 1e-5);
  EXPECT_NEAR(B.EyePosition.Z, A.EyePosition.Z, 1e-5);
  for (int J = 0; J < Original.Height; ++J)
    for (int I = 0; I < Original.Width; ++I) {
      size_t P = size_t(J) * Original.Width + I;
      if (!Original.ObjectId[P]) {
        EXPECT_EQ(Imported.Depth[P], 0.0f);
        continue;
      }
      ASSERT_NEAR(Imported.Depth[P], Original.Depth[P],
                  2e-7 * Original.Depth[P]);
      EXPECT_NEAR(Imported.NormalX[P], Original.NormalX[P], 1e-6);
      EXPECT_NEAR(Imported.NormalY[P], Original.NormalY[P], 1e-6);
      EXPECT_NEAR(Imported.NormalZ[P], Original.NormalZ[P], 1e-6);
      double D = Original.Depth[P];
      Vec3 PA = transformPoint(A.ViewInverse, {double(I), double(J), D});
      Vec3 PB = transformPoint(B.ViewInverse, {double(I), double(J), D});
      ASSERT_LT(distance(PA, PB), 1e-5 * distance(PA, A.EyePosition))
          << I << "," << J;
    }
}

TEST(ImageIOTest, ImportsForeignPasses) {
  TempDir T;
  Scene S = defaultScene();
  const int W = 48, H = 36;
  GBuffer G = renderedGBuffer(W, H);
  size_t N = G.pixelCount();
  Plane<float> Z(N), Id(N), Junk(N, 0.5f);
  for (size_t P = 0; P < N; ++P) {
    Z[P] = G.ObjectId[P] ? float(1.0 / G.Depth[P]) : 1e10f;
    Id[P] = float(G.ObjectId[P]);
  }
  auto Attrs = cameraAttributes(S.Cam, W, H);
  // Blender's single-layer names, out of order, with passes to ignore.
  std::string Path = T.file("blender.exr");
  writeExr(Path, W, H,
           {"R", "Normal.Z", "IndexOB", "Depth.Z", "Normal.X",
            "CryptoObject00.R", "Normal.Y"},
           {&Junk, &G.NormalZ, &Id, &Z, &G.NormalX, &Junk, &G.NormalY}, Attrs);
  Result<GBuffer> R = readGBuffer(Path);
  ASSERT_TRUE(bool(R)) << R.message();
  expectSameGeometry(G, *R);

  // Multilayer names and a plain Z.
  Path = T.file("layered.exr");
  writeExr(Path, W, H,
           {"ViewLayer.N.X", "ViewLayer.N.Y", "ViewLayer.N.Z", "Z",
            "ViewLayer.IndexOB.X"},
           {&G.NormalX, &G.NormalY, &G.NormalZ, &Z, &Id}, Attrs);
  R = readGBuffer(Path);
  ASSERT_TRUE(bool(R)) << R.message();
  expectSameGeometry(G, *R);
}

TEST(ImageIOTest, ImportWithoutIdsMakesOneObject) {
  TempDir T;
  Scene S = defaultScene();
  S.Objects.resize(2); // floor and a sphere, the floor behind everything
  Result<GBuffer> G = renderGBuffer(S, 32, 24);
  ASSERT_TRUE(bool(G));
  size_t N = G->pixelCount();
  Plane<float> Z(N);
  for (size_t P = 0; P < N; ++P)
    Z[P] = float(1.0 / G->Depth[P]);
  std::string Path = T.file("noid.exr");
  writeExr(Path, 32, 24, {"Z", "N.X", "N.Y", "N.Z"},
           {&Z, &G->NormalX, &G->NormalY, &G->NormalZ},
           cameraAttributes(S.Cam, 32, 24));
  Result<GBuffer> R = readGBuffer(Path);
  ASSERT_TRUE(bool(R)) << R.message();
  EXPECT_EQ(R->Objects.size(), 1u);
  EXPECT_EQ(R->ObjectId, Plane<uint32_t>(N, 1u));
}

TEST(ImageIOTest, ImportOfOurFileWithoutItsHeader) {
  // The standard camera attributes we write agree with our importer.
  TempDir T;
  GBuffer G = renderedGBuffer(40, 30);
  std::string Ours = T.file("ours.exr");
  ASSERT_TRUE(bool(writeGBuffer(Ours, G)));
  auto In = OIIO::ImageInput::open(Ours);
  ASSERT_TRUE(In);
  OIIO::ImageSpec Spec = In->spec();
  std::vector<float> Data(G.pixelCount() * Spec.nchannels);
  ASSERT_TRUE(In->read_image(0, 0, 0, Spec.nchannels, OIIO::TypeDesc::FLOAT,
                             Data.data()));
  In->close();
  OIIO::ImageSpec Stripped(Spec.width, Spec.height, Spec.nchannels,
                           OIIO::TypeDesc::FLOAT);
  Stripped.channelnames = Spec.channelnames;
  for (int C = 0; C < Spec.nchannels; ++C)
    if (Spec.channelnames[C] == "objectId")
      Stripped.channelnames[C] = "ObjectIndex"; // as a float channel now
  for (const char *A : {"worldToCamera", "worldToNDC"})
    Stripped.extra_attribs.add_or_replace(*Spec.find_attribute(A));
  // The ids were read as normalised floats; write them back as integers.
  for (size_t P = 0; P < G.pixelCount(); ++P)
    for (int C = 0; C < Spec.nchannels; ++C)
      if (Spec.channelnames[C] == "objectId")
        Data[P * Spec.nchannels + C] = float(G.ObjectId[P]);
  std::string Foreign = T.file("foreign.exr");
  auto Out = OIIO::ImageOutput::create(Foreign);
  ASSERT_TRUE(Out->open(Foreign, Stripped));
  ASSERT_TRUE(Out->write_image(OIIO::TypeDesc::FLOAT, Data.data()));
  Out->close();
  Result<GBuffer> R = readGBuffer(Foreign);
  ASSERT_TRUE(bool(R)) << R.message();
  expectSameGeometry(G, *R);
  // "depth" is taken as 1/distance, so depth is exact here, and st.s,
  // st.t and the derivatives are ours.
  EXPECT_TRUE(bitEqual(R->Depth, G.Depth));
  EXPECT_TRUE(bitEqual(R->S, G.S));
  EXPECT_TRUE(bitEqual(R->T, G.T));
  EXPECT_TRUE(bitEqual(R->DsDx, G.DsDx));
  EXPECT_TRUE(bitEqual(R->DtDy, G.DtDy));
}

TEST(ImageIOTest, ImportsForeignSurfaceCoordinates) {
  TempDir T;
  Scene S = defaultScene();
  const int W = 32, H = 24;
  GBuffer G = renderedGBuffer(W, H);
  size_t N = G.pixelCount();
  Plane<float> Z(N), V(N);
  for (size_t P = 0; P < N; ++P) {
    Z[P] = G.ObjectId[P] ? float(1.0 / G.Depth[P]) : 1e10f;
    V[P] = 1 - G.T[P]; // a v that grows upwards
  }
  auto Attrs = cameraAttributes(S.Cam, W, H);
  auto expectST = [&](const GBuffer &R, bool Derivatives) {
    for (size_t P = 0; P < N; ++P) {
      ASSERT_EQ(R.S[P], G.S[P]) << P;
      ASSERT_NEAR(R.T[P], G.T[P], 1e-7) << P;
      ASSERT_EQ(R.DsDx[P], Derivatives ? G.DsDx[P] : 0.0f) << P;
      ASSERT_EQ(R.DtDy[P], Derivatives ? G.DtDy[P] : 0.0f) << P;
    }
  };
  // Blender's multilayer UV pass (U, V and A), v upwards.
  std::string Path = T.file("blender-uv.exr");
  writeExr(Path, W, H,
           {"ViewLayer.Depth.Z", "ViewLayer.Normal.X", "ViewLayer.Normal.Y",
            "ViewLayer.Normal.Z", "ViewLayer.UV.U", "ViewLayer.UV.V"},
           {&Z, &G.NormalX, &G.NormalY, &G.NormalZ, &G.S, &V}, Attrs);
  Result<GBuffer> R = readGBuffer(Path);
  ASSERT_TRUE(bool(R)) << R.message();
  expectST(*R, false);
  // An AOV named uv as a vector, and plain u, v.
  for (auto [U, Vn] : {std::pair<const char *, const char *>{"uv.x", "uv.y"},
                       {"UV.R", "UV.G"},
                       {"u", "v"}}) {
    Path = T.file(std::string("aov-") + U + ".exr");
    writeExr(Path, W, H, {"Z", "N.X", "N.Y", "N.Z", U, Vn},
             {&Z, &G.NormalX, &G.NormalY, &G.NormalZ, &G.S, &V}, Attrs);
    R = readGBuffer(Path);
    ASSERT_TRUE(bool(R)) << R.message();
    expectST(*R, false);
  }
  // s and t, with our derivative channels.
  Path = T.file("st.exr");
  writeExr(
      Path, W, H, {"Z", "N.X", "N.Y", "N.Z", "s", "t", "dsdx", "dtdy"},
      {&Z, &G.NormalX, &G.NormalY, &G.NormalZ, &G.S, &G.T, &G.DsDx, &G.DtDy},
      Attrs);
  R = readGBuffer(Path);
  ASSERT_TRUE(bool(R)) << R.message();
  expectST(*R, true);
  EXPECT_EQ(R->DsDy, Plane<float>(N, 0.0f)) << "absent: 0";
  // Without UVs: every surface plane is 0.
  Path = T.file("nouv.exr");
  writeExr(Path, W, H, {"Z", "N.X", "N.Y", "N.Z"},
           {&Z, &G.NormalX, &G.NormalY, &G.NormalZ}, Attrs);
  R = readGBuffer(Path);
  ASSERT_TRUE(bool(R)) << R.message();
  for (const Plane<float> *Surface :
       {&R->S, &R->T, &R->DsDx, &R->DsDy, &R->DtDx, &R->DtDy})
    EXPECT_EQ(*Surface, Plane<float>(N, 0.0f));
}

/// Our G-buffer file rewritten with only the channels Keep allows.
void rewriteWithChannels(const std::string &From, const std::string &To,
                         const std::function<bool(const std::string &)> &Keep) {
  auto In = OIIO::ImageInput::open(From);
  ASSERT_TRUE(In);
  OIIO::ImageSpec Spec = In->spec();
  std::vector<int> Kept;
  for (int C = 0; C < Spec.nchannels; ++C)
    if (Keep(Spec.channelnames[C]))
      Kept.push_back(C);
  OIIO::ImageSpec Out = Spec;
  Out.nchannels = int(Kept.size());
  Out.channelnames.clear();
  Out.channelformats.clear();
  Out.z_channel = -1;
  size_t N = size_t(Spec.width) * Spec.height;
  std::vector<std::vector<uint32_t>> Planes;
  for (int C : Kept) {
    Out.channelnames.push_back(Spec.channelnames[C]);
    Out.channelformats.push_back(Spec.channelformat(C));
    Planes.emplace_back(N);
    // 4-byte channels, read in their own format.
    ASSERT_TRUE(In->read_image(0, 0, C, C + 1, Spec.channelformat(C),
                               Planes.back().data()));
  }
  In->close();
  std::vector<uint32_t> Data(N * Kept.size());
  for (size_t P = 0; P < N; ++P)
    for (size_t C = 0; C < Kept.size(); ++C)
      Data[P * Kept.size() + C] = Planes[C][P];
  auto Writer = OIIO::ImageOutput::create(To);
  ASSERT_TRUE(Writer->open(To, Out)) << Writer->geterror();
  ASSERT_TRUE(Writer->write_image(OIIO::TypeDesc::UNKNOWN, Data.data()))
      << Writer->geterror();
  Writer->close();
}

TEST(ImageIOTest, OurFilesWithoutSurfaceCoordinates) {
  TempDir T;
  GBuffer G = renderedGBuffer(20, 15);
  std::string Path = T.file("g.exr");
  ASSERT_TRUE(bool(writeGBuffer(Path, G)));
  auto isSurface = [](const std::string &Name) {
    return Name.rfind("st.", 0) == 0 || Name.rfind("ds", 0) == 0 ||
           Name.rfind("dt", 0) == 0;
  };
  // As files written before the channels existed: read, with zeros.
  std::string Old = T.file("old.exr");
  rewriteWithChannels(Path, Old,
                      [&](const std::string &N) { return !isSurface(N); });
  Result<GBuffer> R = readGBuffer(Old);
  ASSERT_TRUE(bool(R)) << R.message();
  EXPECT_TRUE(bitEqual(R->Depth, G.Depth));
  EXPECT_EQ(R->S, Plane<float>(G.pixelCount(), 0.0f));
  EXPECT_EQ(R->DtDy, Plane<float>(G.pixelCount(), 0.0f));
  // Some of them but not all: an error naming the missing one.
  std::string Partial = T.file("partial.exr");
  rewriteWithChannels(Path, Partial,
                      [](const std::string &N) { return N != "dtdx"; });
  R = readGBuffer(Partial);
  ASSERT_FALSE(bool(R));
  EXPECT_EQ(R.diagnostics()[0].File, Partial);
  EXPECT_TRUE(mentions(R.diagnostics(), "channel 'dtdx': missing"))
      << R.message();
}

TEST(ImageIOTest, ForeignWithoutCameraNamesTheAttributes) {
  TempDir T;
  Plane<float> P(4, 1.0f);
  std::string Path = T.file("nocam.exr");
  writeExr(Path, 2, 2, {"Z", "N.X", "N.Y", "N.Z"}, {&P, &P, &P, &P}, {});
  Result<GBuffer> R = readGBuffer(Path);
  ASSERT_FALSE(bool(R));
  EXPECT_EQ(R.diagnostics()[0].File, Path);
  EXPECT_TRUE(mentions(R.diagnostics(),
                       "worldToCamera (missing) and worldToNDC (missing)"))
      << R.message();

  Mat4 I = identityMatrix();
  writeExr(Path, 2, 2, {"Z", "N.X", "N.Y", "N.Z"}, {&P, &P, &P, &P},
           {{"worldToCamera", I}});
  R = readGBuffer(Path);
  ASSERT_FALSE(bool(R));
  EXPECT_TRUE(mentions(R.diagnostics(), "worldToNDC (missing)")) << R.message();
  EXPECT_FALSE(mentions(R.diagnostics(), "worldToCamera (missing)"))
      << R.message();

  // An orthographic worldToNDC cannot give a pinhole view_inverse.
  writeExr(Path, 2, 2, {"Z", "N.X", "N.Y", "N.Z"}, {&P, &P, &P, &P},
           {{"worldToCamera", I}, {"worldToNDC", I}});
  R = readGBuffer(Path);
  ASSERT_FALSE(bool(R));
  EXPECT_TRUE(
      mentions(R.diagnostics(), "worldToNDC: not a perspective projection"))
      << R.message();
}

TEST(ImageIOTest, ForeignWithoutPassesNamesThem) {
  TempDir T;
  Plane<float> P(4, 1.0f);
  std::string Path = T.file("rgb.exr");
  writeExr(Path, 2, 2, {"R", "G", "B"}, {&P, &P, &P}, {});
  Result<GBuffer> R = readGBuffer(Path);
  ASSERT_FALSE(bool(R));
  EXPECT_TRUE(mentions(R.diagnostics(), "no depth channel")) << R.message();
  EXPECT_TRUE(mentions(R.diagnostics(), "no normal channels")) << R.message();
  for (const Diagnostic &D : R.diagnostics())
    EXPECT_EQ(D.File, Path);
}

TEST(ImageIOTest, CorruptHeaderIsDiagnosed) {
  TempDir T;
  GBuffer G = renderedGBuffer(16, 12);
  std::string Path = T.file("g.exr");
  ASSERT_TRUE(bool(writeGBuffer(Path, G)));
  auto In = OIIO::ImageInput::open(Path);
  ASSERT_TRUE(In);
  OIIO::ImageSpec Spec = In->spec();
  std::vector<unsigned char> Data(G.pixelCount() * Spec.pixel_bytes(true));
  ASSERT_TRUE(In->read_image(0, 0, 0, Spec.nchannels, OIIO::TypeDesc::UNKNOWN,
                             Data.data()));
  In->close();

  auto rewrite = [&](const OIIO::ImageSpec &S) {
    auto Out = OIIO::ImageOutput::create(Path);
    ASSERT_TRUE(Out->open(Path, S));
    ASSERT_TRUE(Out->write_image(OIIO::TypeDesc::UNKNOWN, Data.data()));
    Out->close();
  };
  OIIO::ImageSpec Fewer = Spec;
  Fewer.attribute("shaderjit:objectCount", 2);
  rewrite(Fewer);
  Result<GBuffer> R = readGBuffer(Path);
  ASSERT_FALSE(bool(R));
  EXPECT_TRUE(mentions(R.diagnostics(), "channel 'objectId': id "))
      << R.message();

  OIIO::ImageSpec NoMatrix = Spec;
  NoMatrix.erase_attribute("shaderjit:object2:modelInverse");
  rewrite(NoMatrix);
  R = readGBuffer(Path);
  ASSERT_FALSE(bool(R));
  EXPECT_TRUE(mentions(R.diagnostics(),
                       "attribute shaderjit:object2:modelInverse: missing"))
      << R.message();

  OIIO::ImageSpec Newer = Spec;
  Newer.attribute("shaderjit:version", 99);
  rewrite(Newer);
  R = readGBuffer(Path);
  ASSERT_FALSE(bool(R));
  EXPECT_TRUE(mentions(R.diagnostics(), "unsupported G-buffer version 99"))
      << R.message();
}

TEST(ImageIOTest, GBufferErrors) {
  TempDir T;
  std::string Missing = T.file("none.exr");
  Result<GBuffer> R = readGBuffer(Missing);
  ASSERT_FALSE(bool(R));
  EXPECT_EQ(R.diagnostics()[0].File, Missing);

  GBuffer Empty;
  Status S = writeGBuffer(T.file("e.exr"), Empty);
  ASSERT_FALSE(bool(S));
  EXPECT_TRUE(mentions(S.diagnostics(), "empty"));

  GBuffer G;
  G.resize(2, 2);
  G.ObjectId[3] = 1;
  S = writeGBuffer(T.file("bad.exr"), G);
  ASSERT_FALSE(bool(S));
  EXPECT_TRUE(mentions(S.diagnostics(), "exceeds the object count 0"))
      << S.message();

  G.Objects.resize(1);
  std::string Dir = T.file("nope/g.exr");
  S = writeGBuffer(Dir, G);
  ASSERT_FALSE(bool(S));
  EXPECT_EQ(S.diagnostics()[0].File, Dir);
}

} // namespace
