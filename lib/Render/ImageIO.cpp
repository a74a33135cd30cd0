//===- ImageIO.cpp - Images and G-buffers through OpenImageIO -------------===//
///
/// \file
/// Image and G-buffer files (docs/gbuffer.md):
///  1. writeImage: .exr (and .hdr) as float RGB; anything else as 8-bit with
///     the sRGB transfer curve applied to the clamped linear values;
///     readImage undoes the curve for 8/16-bit files that are not marked
///     linear;
///  2. writeGBuffer: one scanline EXR, zip-compressed, with float channels
///     depth, Z (= 1/depth, the camera distance other tools expect), N.X,
///     N.Y, N.Z, the surface coordinates st.s, st.t and their derivatives
///     dsdx, dsdy, dtdx, dtdy, and a UINT objectId channel (OIIO would
///     normalise an integer channel converted to float), per-channel formats
///     through
///     ImageSpec::channelformats; the header holds shaderjit:* attributes
///     with every object's name, eye position and matrices as doubles (M44d,
///     V3d), so they round-trip exactly, plus the standard worldToCamera and
///     worldToNDC for other tools;
///  3. readGBuffer: channels are looked up by name (OIIO and OpenEXR reorder
///     them). A file with the shaderjit header reads back bit-exactly; any
///     other EXR is imported from the pass names common renderers use and
///     the standard camera attributes, from which view_inverse is rebuilt;
///     surface coordinates from the usual UV pass names, 0 without them.
/// Every failure is a diagnostic naming the file and the channel or
/// attribute.
///
//===----------------------------------------------------------------------===//

#include "RenderInternal.h"
#include "shaderjit/Image.h"

#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstring>
#include <limits>

namespace shaderjit {

using namespace render;

namespace {

constexpr int GBufferVersion = 1;

/// The surface-coordinate channels, in the order of GBuffer::S, T, DsDx,
/// DsDy, DtDx, DtDy (surfacePlanes).
const char *const SurfaceChannels[6] = {"st.s", "st.t", "dsdx",
                                        "dsdy", "dtdx", "dtdy"};

std::array<Plane<float> *, 6> surfacePlanes(GBuffer &G) {
  return {&G.S, &G.T, &G.DsDx, &G.DsDy, &G.DtDx, &G.DtDy};
}
std::array<const Plane<float> *, 6> surfacePlanes(const GBuffer &G) {
  return {&G.S, &G.T, &G.DsDx, &G.DsDy, &G.DtDx, &G.DtDy};
}

std::string lower(std::string S) {
  for (char &C : S)
    C = char(std::tolower((unsigned char)C));
  return S;
}

std::string extension(const std::string &Path) {
  size_t Dot = Path.find_last_of('.');
  size_t Slash = Path.find_last_of('/');
  if (Dot == std::string::npos || (Slash != std::string::npos && Dot < Slash))
    return "";
  return lower(Path.substr(Dot));
}

std::string oiioError(const std::string &Specific) {
  std::string E = Specific.empty() ? OIIO::geterror() : Specific;
  while (!E.empty() && (E.back() == '\n' || E.back() == ' '))
    E.pop_back();
  return E.empty() ? "unknown OpenImageIO error" : E;
}

float decodeSRGB(float E) {
  return E <= 0.04045f ? E / 12.92f : float(std::pow((E + 0.055) / 1.055, 2.4));
}

/// Opens Path for writing with Spec; on failure a diagnostic naming the file.
Status writeFile(const std::string &Path, const std::string &What,
                 const OIIO::ImageSpec &Spec, OIIO::TypeDesc Format,
                 const void *Data) {
  auto Out = OIIO::ImageOutput::create(Path);
  if (!Out)
    return Diagnostic::error(Path,
                             "cannot write " + What + ": " + oiioError(""));
  if (!Out->open(Path, Spec))
    return Diagnostic::error(Path, "cannot write " + What + ": " +
                                       oiioError(Out->geterror()));
  if (!Out->write_image(Format, Data)) {
    std::string E = oiioError(Out->geterror());
    Out->close();
    return Diagnostic::error(Path, "cannot write " + What + ": " + E);
  }
  if (!Out->close())
    return Diagnostic::error(Path, "cannot write " + What + ": " +
                                       oiioError(Out->geterror()));
  return Ok{};
}

/// Reads one channel of the open image into Out (Width * Height values).
bool readChannel(OIIO::ImageInput &In, int Channel, OIIO::TypeDesc Format,
                 void *Out) {
  return In.read_image(0, 0, Channel, Channel + 1, Format, Out);
}

Mat4 transpose(const Mat4 &M) {
  Mat4 T;
  for (int R = 0; R < 4; ++R)
    for (int C = 0; C < 4; ++C)
      T[C * 4 + R] = M[R * 4 + C];
  return T;
}

/// A matrix attribute as 16 doubles; float matrices are widened.
bool getMatrixAttribute(const OIIO::ImageSpec &Spec, const std::string &Name,
                        bool RequireDouble, Mat4 &Out, std::string &Why) {
  const OIIO::ParamValue *P = Spec.find_attribute(Name, OIIO::TypeUnknown,
                                                  /*casesensitive=*/true);
  if (!P) {
    Why = "missing";
    return false;
  }
  OIIO::TypeDesc T = P->type();
  if (T.basevalues() != 16 || P->nvalues() != 1 ||
      (T.basetype != OIIO::TypeDesc::DOUBLE &&
       (RequireDouble || T.basetype != OIIO::TypeDesc::FLOAT))) {
    Why = std::string("has type ") + T.c_str() + ", expected " +
          (RequireDouble ? "a 4x4 double matrix" : "a 4x4 matrix");
    return false;
  }
  for (int K = 0; K < 16; ++K)
    Out[K] = T.basetype == OIIO::TypeDesc::DOUBLE
                 ? static_cast<const double *>(P->data())[K]
                 : static_cast<const float *>(P->data())[K];
  for (double V : Out)
    if (!std::isfinite(V)) {
      Why = "has non-finite entries";
      return false;
    }
  return true;
}

/// The camera frame recovered from one of our view_inverse matrices:
/// its columns are A*right, C*up, (eye, 1) and a forward-ish vector.
bool cameraFromViewInverse(const Mat4 &V, Vec3 &Eye, Vec3 &Right, Vec3 &Up,
                           Vec3 &Forward) {
  Vec3 Col0{V[0], V[4], V[8]}, Col1{V[1], V[5], V[9]};
  Vec3 Col3{V[3], V[7], V[11]};
  if (V[12] != 0 || V[13] != 0 || V[14] != 1 || V[15] != 0)
    return false;
  Eye = {V[2], V[6], V[10]};
  Right = normalize(Col0);
  Up = scale(normalize(Col1), -1);
  Forward = normalize(
      sub(sub(Col3, scale(Right, dot(Col3, Right))), scale(Up, dot(Col3, Up))));
  // (right, up, forward) is a left-handed frame.
  return std::fabs(dot(Right, Up)) < 1e-9 && isFinite(Forward) &&
         length(Forward) > 0.5 && dot(cross(Right, Up), Forward) < 0;
}

/// Finds a channel by any of Names: exact names first, then, for names with
/// a dot, a layer-prefixed "<layer>.<name>" when exactly one matches.
int findChannel(const OIIO::ImageSpec &Spec,
                std::initializer_list<const char *> Names,
                std::string &Ambiguity) {
  for (const char *N : Names)
    for (int C = 0; C < Spec.nchannels; ++C)
      if (Spec.channelnames[C] == N)
        return C;
  for (const char *N : Names) {
    if (!std::strchr(N, '.'))
      continue;
    std::string Suffix = std::string(".") + N;
    int Found = -1;
    for (int C = 0; C < Spec.nchannels; ++C) {
      const std::string &Ch = Spec.channelnames[C];
      if (Ch.size() > Suffix.size() &&
          Ch.compare(Ch.size() - Suffix.size(), Suffix.size(), Suffix) == 0 &&
          lower(Ch).rfind("crypto", 0) != 0) {
        if (Found >= 0) {
          Ambiguity = "channels '" + Spec.channelnames[Found] + "' and '" + Ch +
                      "' both match";
          return -1;
        }
        Found = C;
      }
    }
    if (Found >= 0)
      return Found;
  }
  return -1;
}

std::string checkSize(const std::string &Path, int W, int H,
                      std::vector<Diagnostic> &D) {
  std::string Message;
  if (!checkImageSize(W, H, Message))
    D.push_back(Diagnostic::error(Path, Message));
  return Message;
}

Result<GBuffer> readOurs(const std::string &Path, OIIO::ImageInput &In,
                         const OIIO::ImageSpec &Spec);
Result<GBuffer> importForeign(const std::string &Path, OIIO::ImageInput &In,
                              const OIIO::ImageSpec &Spec);

} // namespace

Status writeImage(const std::string &Path, const Image &Img) {
  if (Img.Width <= 0 || Img.Height <= 0 ||
      Img.RGB.size() != size_t(Img.Width) * size_t(Img.Height) * 3)
    return Diagnostic::error(Path, "cannot write image: it is empty or its "
                                   "pixel data does not match its size");
  std::string Ext = extension(Path);
  if (Ext == ".exr" || Ext == ".hdr") {
    OIIO::ImageSpec Spec(Img.Width, Img.Height, 3, OIIO::TypeDesc::FLOAT);
    Spec.attribute("oiio:ColorSpace", "Linear");
    return writeFile(Path, "image", Spec, OIIO::TypeDesc::FLOAT,
                     Img.RGB.data());
  }
  std::vector<uint8_t> Bytes(Img.RGB.size());
  for (size_t K = 0; K < Bytes.size(); ++K)
    Bytes[K] = encodeSRGB(Img.RGB[K]);
  OIIO::ImageSpec Spec(Img.Width, Img.Height, 3, OIIO::TypeDesc::UINT8);
  Spec.attribute("oiio:ColorSpace", "sRGB");
  return writeFile(Path, "image", Spec, OIIO::TypeDesc::UINT8, Bytes.data());
}

Result<Image> readImage(const std::string &Path) {
  auto In = OIIO::ImageInput::open(Path);
  if (!In)
    return Diagnostic::error(Path, "cannot read image: " + oiioError(""));
  const OIIO::ImageSpec &Spec = In->spec();
  std::vector<Diagnostic> D;
  checkSize(Path, Spec.width, Spec.height, D);
  if (!D.empty())
    return D;
  if (Spec.nchannels < 1 || Spec.depth > 1)
    return Diagnostic::error(Path, "cannot read image: expected a 2D image "
                                   "with at least one channel");
  std::string Ambiguity;
  int R = findChannel(Spec, {"R"}, Ambiguity);
  int G = findChannel(Spec, {"G"}, Ambiguity);
  int B = findChannel(Spec, {"B"}, Ambiguity);
  if (R < 0 || G < 0 || B < 0) {
    // Unnamed or grey images: take the first channels in order.
    R = 0;
    G = Spec.nchannels >= 3 ? 1 : 0;
    B = Spec.nchannels >= 3 ? 2 : 0;
  }
  size_t N = size_t(Spec.width) * size_t(Spec.height);
  Image Img(Spec.width, Spec.height);
  std::vector<float> Plane(N);
  bool Encoded = !Spec.format.is_floating_point();
  std::string Space = lower(Spec.get_string_attribute("oiio:ColorSpace"));
  if (Space == "linear" || Space == "scene_linear")
    Encoded = false;
  int Channels[3] = {R, G, B};
  for (int K = 0; K < 3; ++K) {
    if (!readChannel(*In, Channels[K], OIIO::TypeDesc::FLOAT, Plane.data()))
      return Diagnostic::error(Path, "cannot read channel '" +
                                         Spec.channelnames[Channels[K]] +
                                         "': " + oiioError(In->geterror()));
    for (size_t P = 0; P < N; ++P)
      Img.RGB[P * 3 + K] = Encoded ? decodeSRGB(Plane[P]) : Plane[P];
  }
  return Img;
}

Status writeGBuffer(const std::string &Path, const GBuffer &G) {
  size_t N = G.pixelCount();
  if (G.Width <= 0 || G.Height <= 0 || G.ObjectId.size() != N ||
      G.Depth.size() != N || G.NormalX.size() != N || G.NormalY.size() != N ||
      G.NormalZ.size() != N)
    return Diagnostic::error(Path, "cannot write G-buffer: it is empty or "
                                   "its planes do not match its size");
  for (size_t P = 0; P < N; ++P)
    if (G.ObjectId[P] > G.Objects.size())
      return Diagnostic::error(
          Path,
          "cannot write G-buffer: object id " + std::to_string(G.ObjectId[P]) +
              " at pixel (" + std::to_string(P % G.Width) + ", " +
              std::to_string(P / G.Width) + ") exceeds the object count " +
              std::to_string(G.Objects.size()));
  if (G.Objects.size() > size_t(std::numeric_limits<int>::max()))
    return Diagnostic::error(Path, "cannot write G-buffer: too many objects");

  // Float channels, then the id.
  constexpr int Floats = 5 + 6;
  OIIO::ImageSpec Spec(G.Width, G.Height, Floats + 1, OIIO::TypeDesc::FLOAT);
  Spec.channelnames = {"depth", "Z", "N.X", "N.Y", "N.Z"};
  Spec.channelnames.insert(Spec.channelnames.end(), std::begin(SurfaceChannels),
                           std::end(SurfaceChannels));
  Spec.channelnames.push_back("objectId");
  Spec.channelformats.assign(Floats, OIIO::TypeDesc::FLOAT);
  Spec.channelformats.push_back(OIIO::TypeDesc::UINT);
  Spec.z_channel = 1;
  Spec.attribute("compression", "zip");
  Spec.attribute("shaderjit:version", GBufferVersion);
  Spec.attribute("shaderjit:width", G.Width);
  Spec.attribute("shaderjit:height", G.Height);
  Spec.attribute("shaderjit:objectCount", int(G.Objects.size()));
  const OIIO::TypeDesc M44d(OIIO::TypeDesc::DOUBLE, OIIO::TypeDesc::MATRIX44);
  const OIIO::TypeDesc V3d(OIIO::TypeDesc::DOUBLE, OIIO::TypeDesc::VEC3,
                           OIIO::TypeDesc::VECTOR);
  for (size_t K = 0; K < G.Objects.size(); ++K) {
    const ObjectGeometry &O = G.Objects[K];
    std::string Prefix = "shaderjit:object" + std::to_string(K + 1) + ":";
    Spec.attribute(Prefix + "name", O.Name);
    double Eye[3] = {O.EyePosition.X, O.EyePosition.Y, O.EyePosition.Z};
    Spec.attribute(Prefix + "eyePosition", V3d, Eye);
    Spec.attribute(Prefix + "viewInverse", M44d, O.ViewInverse.data());
    Spec.attribute(Prefix + "modelInverse", M44d, O.ModelInverse.data());
    Spec.attribute(Prefix + "shadeInverse", M44d, O.ShadeInverse.data());
  }
  // The standard camera attributes (Imath's row-vector convention, float),
  // so that compositing tools and our own importer can use the file.
  Vec3 Eye, Right, Up, Forward;
  Mat4 ScreenFromWorld;
  if (!G.Objects.empty() &&
      cameraFromViewInverse(G.Objects[0].ViewInverse, Eye, Right, Up,
                            Forward) &&
      invert(G.Objects[0].ViewInverse, ScreenFromWorld)) {
    Mat4 WorldToCamera = {Right.X,   Right.Y,   Right.Z,   -dot(Right, Eye),
                          Up.X,      Up.Y,      Up.Z,      -dot(Up, Eye),
                          Forward.X, Forward.Y, Forward.Z, -dot(Forward, Eye),
                          0,         0,         0,         1};
    Mat4 NdcFromScreen = {1.0 / G.Width,
                          0,
                          0,
                          0.5 / G.Width,
                          0,
                          1.0 / G.Height,
                          0,
                          0.5 / G.Height,
                          0,
                          0,
                          1,
                          0,
                          0,
                          0,
                          0,
                          1};
    Mat4 WorldToNDC = multiply(NdcFromScreen, ScreenFromWorld);
    float W2C[16], W2N[16];
    Mat4 A = transpose(WorldToCamera), B = transpose(WorldToNDC);
    for (int K = 0; K < 16; ++K) {
      W2C[K] = float(A[K]);
      W2N[K] = float(B[K]);
    }
    Spec.attribute("worldToCamera", OIIO::TypeMatrix, W2C);
    Spec.attribute("worldToNDC", OIIO::TypeMatrix, W2N);
  }

  // Interleave in the native per-channel formats (TypeDesc::UNKNOWN).
  // Surface planes are optional in a GBuffer built by hand: missing is 0.
  auto Surface = surfacePlanes(G);
  constexpr size_t Stride = Floats * sizeof(float) + sizeof(uint32_t);
  std::vector<unsigned char> Data(N * Stride);
  for (size_t P = 0; P < N; ++P) {
    float D = G.Depth[P];
    float Z =
        D > 0 ? float(1.0 / double(D)) : std::numeric_limits<float>::infinity();
    float F[Floats] = {D, Z, G.NormalX[P], G.NormalY[P], G.NormalZ[P]};
    for (int K = 0; K < 6; ++K)
      F[5 + K] = Surface[K]->size() == N ? (*Surface[K])[P] : 0.0f;
    std::memcpy(&Data[P * Stride], F, sizeof F);
    std::memcpy(&Data[P * Stride + sizeof F], &G.ObjectId[P], sizeof(uint32_t));
  }
  return writeFile(Path, "G-buffer", Spec, OIIO::TypeDesc::UNKNOWN,
                   Data.data());
}

Result<GBuffer> readGBuffer(const std::string &Path) {
  auto In = OIIO::ImageInput::open(Path);
  if (!In)
    return Diagnostic::error(Path, "cannot read G-buffer: " + oiioError(""));
  const OIIO::ImageSpec Spec = In->spec();
  std::vector<Diagnostic> D;
  checkSize(Path, Spec.width, Spec.height, D);
  if (!D.empty())
    return D;
  if (Spec.depth > 1)
    return Diagnostic::error(Path, "cannot read G-buffer: volume images are "
                                   "not supported");
  if (Spec.find_attribute("shaderjit:objectCount", OIIO::TypeUnknown, true))
    return readOurs(Path, *In, Spec);
  return importForeign(Path, *In, Spec);
}

namespace {

Result<GBuffer> readOurs(const std::string &Path, OIIO::ImageInput &In,
                         const OIIO::ImageSpec &Spec) {
  std::vector<Diagnostic> D;
  auto fail = [&](const std::string &Message) {
    D.push_back(Diagnostic::error(Path, Message));
  };
  int Version = Spec.get_int_attribute("shaderjit:version", 0);
  if (Version < 1 || Version > GBufferVersion) {
    fail("attribute shaderjit:version: unsupported G-buffer version " +
         std::to_string(Version) + " (this build reads version " +
         std::to_string(GBufferVersion) + ")");
    return D;
  }
  const OIIO::ParamValue *CountAttr = Spec.find_attribute(
      "shaderjit:objectCount", OIIO::TypeInt, /*casesensitive=*/true);
  int Count = Spec.get_int_attribute("shaderjit:objectCount", -1);
  if (!CountAttr || Count < 0) {
    fail("attribute shaderjit:objectCount: expected a non-negative int");
    return D;
  }
  if (Spec.get_int_attribute("shaderjit:width", -1) != Spec.width ||
      Spec.get_int_attribute("shaderjit:height", -1) != Spec.height ||
      Spec.x != 0 || Spec.y != 0)
    fail("attributes shaderjit:width/shaderjit:height do not match the "
         "image's data window " +
         std::to_string(Spec.width) + "x" + std::to_string(Spec.height));

  GBuffer G;
  G.Objects.resize(size_t(Count));
  for (int K = 0; K < Count; ++K) {
    ObjectGeometry &O = G.Objects[size_t(K)];
    std::string Prefix = "shaderjit:object" + std::to_string(K + 1) + ":";
    if (!Spec.find_attribute(Prefix + "name", OIIO::TypeString, true))
      fail("attribute " + Prefix + "name: missing");
    else
      O.Name = Spec.get_string_attribute(Prefix + "name");
    const OIIO::ParamValue *EyeAttr =
        Spec.find_attribute(Prefix + "eyePosition", OIIO::TypeUnknown, true);
    if (!EyeAttr || EyeAttr->type().basetype != OIIO::TypeDesc::DOUBLE ||
        EyeAttr->type().basevalues() != 3) {
      fail("attribute " + Prefix +
           "eyePosition: " + (EyeAttr ? "expected 3 doubles" : "missing"));
    } else {
      const double *E = static_cast<const double *>(EyeAttr->data());
      O.EyePosition = {E[0], E[1], E[2]};
    }
    std::pair<const char *, Mat4 *> Matrices[] = {
        {"viewInverse", &O.ViewInverse},
        {"modelInverse", &O.ModelInverse},
        {"shadeInverse", &O.ShadeInverse}};
    for (auto &[Name, M] : Matrices) {
      std::string Why;
      if (!getMatrixAttribute(Spec, Prefix + Name, /*RequireDouble=*/true, *M,
                              Why))
        fail("attribute " + Prefix + Name + ": " + Why);
    }
  }

  std::string Ambiguity;
  const char *Names[] = {"depth", "N.X", "N.Y", "N.Z", "objectId"};
  int Channels[5];
  for (int K = 0; K < 5; ++K) {
    Channels[K] = findChannel(Spec, {Names[K]}, Ambiguity);
    if (Channels[K] < 0)
      fail(std::string("channel '") + Names[K] + "': missing");
  }
  if (!D.empty())
    return D;

  G.resize(Spec.width, Spec.height);
  Plane<float> *Planes[4] = {&G.Depth, &G.NormalX, &G.NormalY, &G.NormalZ};
  for (int K = 0; K < 4; ++K)
    if (!readChannel(In, Channels[K], OIIO::TypeDesc::FLOAT, Planes[K]->data()))
      return Diagnostic::error(Path, std::string("channel '") + Names[K] +
                                         "': " + oiioError(In.geterror()));
  if (Spec.channelformat(Channels[4]) != OIIO::TypeDesc::UINT)
    return Diagnostic::error(Path, std::string("channel 'objectId': expected "
                                               "uint, got ") +
                                       Spec.channelformat(Channels[4]).c_str());
  if (!readChannel(In, Channels[4], OIIO::TypeDesc::UINT, G.ObjectId.data()))
    return Diagnostic::error(Path,
                             "channel 'objectId': " + oiioError(In.geterror()));
  // The surface coordinates: all six, or none in files written before they
  // existed (the planes stay 0).
  int SurfaceCh[6], Found = 0;
  for (int K = 0; K < 6; ++K) {
    SurfaceCh[K] = findChannel(Spec, {SurfaceChannels[K]}, Ambiguity);
    Found += SurfaceCh[K] >= 0;
  }
  auto Surface = surfacePlanes(G);
  for (int K = 0; K < 6 && Found; ++K) {
    if (SurfaceCh[K] < 0)
      return Diagnostic::error(Path, std::string("channel '") +
                                         SurfaceChannels[K] +
                                         "': missing (the file has other "
                                         "surface-coordinate channels)");
    if (!readChannel(In, SurfaceCh[K], OIIO::TypeDesc::FLOAT,
                     Surface[K]->data()))
      return Diagnostic::error(Path, std::string("channel '") +
                                         SurfaceChannels[K] +
                                         "': " + oiioError(In.geterror()));
  }
  for (size_t P = 0; P < G.pixelCount(); ++P)
    if (G.ObjectId[P] > G.Objects.size())
      return Diagnostic::error(
          Path, "channel 'objectId': id " + std::to_string(G.ObjectId[P]) +
                    " at pixel (" + std::to_string(P % G.Width) + ", " +
                    std::to_string(P / G.Width) +
                    ") exceeds shaderjit:objectCount " + std::to_string(Count));
  return G;
}

/// Most object ids a foreign file may use; each becomes an ObjectGeometry.
constexpr uint32_t MaxForeignObjects = 1u << 16;

Result<GBuffer> importForeign(const std::string &Path, OIIO::ImageInput &In,
                              const OIIO::ImageSpec &Spec) {
  std::vector<Diagnostic> D;
  auto fail = [&](const std::string &Message) {
    D.push_back(Diagnostic::error(Path, Message));
  };

  // 1. Channels by name.
  std::string Ambiguity;
  bool Reciprocal = true;
  int DepthCh = findChannel(Spec, {"depth"}, Ambiguity);
  if (DepthCh < 0 && Ambiguity.empty()) {
    Reciprocal = false;
    DepthCh =
        findChannel(Spec, {"Z", "Depth.Z", "depth.Z", "Depth.V"}, Ambiguity);
  }
  if (DepthCh < 0)
    fail("no depth channel" +
         (Ambiguity.empty() ? std::string() : " (" + Ambiguity + ")") +
         "; looked for depth (1/distance) and Z, Depth.Z, depth.Z, Depth.V "
         "(camera distance)");
  Ambiguity.clear();
  int NormalCh[3] = {-1, -1, -1};
  const char *NormalSets[][3] = {{"N.X", "N.Y", "N.Z"},
                                 {"Normal.X", "Normal.Y", "Normal.Z"},
                                 {"normal.X", "normal.Y", "normal.Z"},
                                 {"N.R", "N.G", "N.B"},
                                 {"Normal.R", "Normal.G", "Normal.B"},
                                 {"normal.R", "normal.G", "normal.B"}};
  for (auto &Set : NormalSets) {
    int C[3];
    for (int K = 0; K < 3; ++K)
      C[K] = findChannel(Spec, {Set[K]}, Ambiguity);
    if (C[0] >= 0 && C[1] >= 0 && C[2] >= 0) {
      std::copy(C, C + 3, NormalCh);
      break;
    }
  }
  if (NormalCh[0] < 0)
    fail("no normal channels" +
         (Ambiguity.empty() ? std::string() : " (" + Ambiguity + ")") +
         "; looked for N.X/N.Y/N.Z, Normal.X/..., normal.X/... (or .R/.G/.B)");
  Ambiguity.clear();
  int IdCh = findChannel(Spec,
                         {"objectId", "IndexOB", "IndexOB.X", "IndexOB.V",
                          "object_id", "ObjectIndex"},
                         Ambiguity);
  if (IdCh < 0 && !Ambiguity.empty())
    fail("object id channel: " + Ambiguity);

  // Surface coordinates, optional: (s, t) in our convention (t grows down
  // the image), or (u, v) with v growing upwards, as Blender's UV pass and
  // most UV AOVs have it.
  struct CoordinateSet {
    const char *S, *T;
    bool UpwardV;
  };
  static const CoordinateSet CoordinateSets[] = {
      {"st.s", "st.t", false}, {"s", "t", false},      {"UV.U", "UV.V", true},
      {"uv.u", "uv.v", true},  {"UV.u", "UV.v", true}, {"UV.X", "UV.Y", true},
      {"UV.x", "UV.y", true},  {"uv.x", "uv.y", true}, {"uv.X", "uv.Y", true},
      {"UV.R", "UV.G", true},  {"uv.R", "uv.G", true}, {"uv.r", "uv.g", true},
      {"u", "v", true},        {"U", "V", true}};
  int CoordCh[2] = {-1, -1};
  bool UpwardV = false;
  for (const CoordinateSet &Set : CoordinateSets) {
    std::string Ignored;
    int C0 = findChannel(Spec, {Set.S}, Ignored);
    int C1 = findChannel(Spec, {Set.T}, Ignored);
    if (C0 >= 0 && C1 >= 0) {
      CoordCh[0] = C0;
      CoordCh[1] = C1;
      UpwardV = Set.UpwardV;
      break;
    }
  }
  int DerivCh[4];
  for (int K = 0; K < 4; ++K) {
    std::string Ignored;
    DerivCh[K] = CoordCh[0] >= 0
                     ? findChannel(Spec, {SurfaceChannels[2 + K]}, Ignored)
                     : -1;
  }

  // 2. The camera.
  Mat4 W2CStored, W2NStored;
  std::string WhyC, WhyN;
  bool HasC = getMatrixAttribute(Spec, "worldToCamera", false, W2CStored, WhyC);
  bool HasN = getMatrixAttribute(Spec, "worldToNDC", false, W2NStored, WhyN);
  if (!HasC || !HasN) {
    std::string Missing;
    if (!HasC)
      Missing += "worldToCamera (" + WhyC + ")";
    if (!HasN)
      Missing += std::string(Missing.empty() ? "" : " and ") + "worldToNDC (" +
                 WhyN + ")";
    fail("not a shaderjit G-buffer and the camera attributes are unusable: " +
         Missing + "; view_inverse cannot be built without them");
  }
  if (!D.empty())
    return D;

  // Imath stores row-vector matrices; ours act on column vectors.
  Mat4 WorldToCamera = transpose(W2CStored), WorldToNDC = transpose(W2NStored);
  Mat4 CamToWorld;
  if (!invert(WorldToCamera, CamToWorld))
    return Diagnostic::error(Path, "attribute worldToCamera: singular");
  Vec3 Eye = transformPoint(CamToWorld, {0, 0, 0});
  Mat4 P = multiply(WorldToNDC, CamToWorld); // camera -> NDC
  // The size of the terms behind each entry of P: the attributes are often
  // floats, so "zero" means small relative to them, not to P.
  Mat4 AbsNDC, AbsCam;
  for (int K = 0; K < 16; ++K) {
    AbsNDC[K] = std::fabs(WorldToNDC[K]);
    AbsCam[K] = std::fabs(CamToWorld[K]);
  }
  Mat4 Mag = multiply(AbsNDC, AbsCam);
  double Scale = 0;
  for (double V : Mag)
    Scale = std::max(Scale, V);
  auto isZero = [&](int K) {
    return std::fabs(P[K]) <= 1e-5 * Mag[K] + 1e-12 * Scale;
  };
  // A pinhole at the camera origin looking down +z: w = k z, and x, y depend
  // on the direction only.
  if (isZero(14) || !isZero(12) || !isZero(13) || !isZero(15) || !isZero(3) ||
      !isZero(7))
    return Diagnostic::error(
        Path, "attribute worldToNDC: not a perspective projection from the "
              "worldToCamera origin along camera +z (orthographic and "
              "off-centre pinholes are not supported)");
  double K = P[14];
  double M00 = P[0], M01 = P[1], M10 = P[4], M11 = P[5];
  double Det = M00 * M11 - M01 * M10;
  if (!(std::fabs(Det) > 1e-12 * Scale * Scale))
    return Diagnostic::error(Path, "attribute worldToNDC: degenerate "
                                   "projection");
  double I00 = M11 / Det, I01 = -M01 / Det, I10 = -M10 / Det, I11 = M00 / Det;
  // NDC (0,0)-(1,1) spans the display window; pixel (i, j) of the data
  // window has its centre at display (i + 0.5 + x - full_x, ...).
  double FullW = Spec.full_width > 0 ? Spec.full_width : Spec.width;
  double FullH = Spec.full_height > 0 ? Spec.full_height : Spec.height;
  double OffX = 0.5 + Spec.x - Spec.full_x, OffY = 0.5 + Spec.y - Spec.full_y;
  // Slope coordinates (x/z, y/z) of pixel (i, j): solve M (x, y) = K ndc - c.
  double Ax = K / FullW, Cx = K * OffX / FullW - P[2];
  double Ay = K / FullH, Cy = K * OffY / FullH - P[6];
  Mat4 ScreenToCam = {I00 * Ax, I01 * Ay, 0, I00 * Cx + I01 * Cy, //
                      I10 * Ax, I11 * Ay, 0, I10 * Cx + I11 * Cy, //
                      0,        0,        0, 1,                   //
                      0,        0,        1, 0};
  Mat4 ViewInverse = multiply(CamToWorld, ScreenToCam);

  // 3. Pixels.
  GBuffer G;
  G.resize(Spec.width, Spec.height);
  size_t N = G.pixelCount();
  std::vector<float> Depth(N), Ids;
  if (!readChannel(In, DepthCh, OIIO::TypeDesc::FLOAT, Depth.data()))
    return Diagnostic::error(Path, "channel '" + Spec.channelnames[DepthCh] +
                                       "': " + oiioError(In.geterror()));
  Plane<float> *Planes[3] = {&G.NormalX, &G.NormalY, &G.NormalZ};
  for (int C = 0; C < 3; ++C)
    if (!readChannel(In, NormalCh[C], OIIO::TypeDesc::FLOAT, Planes[C]->data()))
      return Diagnostic::error(Path, "channel '" +
                                         Spec.channelnames[NormalCh[C]] +
                                         "': " + oiioError(In.geterror()));
  auto Surface = surfacePlanes(G);
  for (int K = 0; K < 6; ++K) {
    int Ch = K < 2 ? CoordCh[K] : DerivCh[K - 2];
    if (Ch >= 0 &&
        !readChannel(In, Ch, OIIO::TypeDesc::FLOAT, Surface[K]->data()))
      return Diagnostic::error(Path, "channel '" + Spec.channelnames[Ch] +
                                         "': " + oiioError(In.geterror()));
  }
  uint32_t MaxId = 0;
  if (IdCh >= 0) {
    OIIO::TypeDesc F = Spec.channelformat(IdCh);
    if (F == OIIO::TypeDesc::UINT || F == OIIO::TypeDesc::INT ||
        F == OIIO::TypeDesc::UINT16 || F == OIIO::TypeDesc::UINT8) {
      if (!readChannel(In, IdCh, OIIO::TypeDesc::UINT, G.ObjectId.data()))
        return Diagnostic::error(Path, "channel '" + Spec.channelnames[IdCh] +
                                           "': " + oiioError(In.geterror()));
    } else {
      Ids.resize(N);
      if (!readChannel(In, IdCh, OIIO::TypeDesc::FLOAT, Ids.data()))
        return Diagnostic::error(Path, "channel '" + Spec.channelnames[IdCh] +
                                           "': " + oiioError(In.geterror()));
      for (size_t Px = 0; Px < N; ++Px) {
        if (!(Ids[Px] >= 0 && Ids[Px] < float(MaxForeignObjects) + 1))
          return Diagnostic::error(
              Path, "channel '" + Spec.channelnames[IdCh] + "': object id " +
                        formatNumber(Ids[Px]) + " at pixel (" +
                        std::to_string(Px % G.Width) + ", " +
                        std::to_string(Px / G.Width) +
                        ") is not a non-negative integer");
        G.ObjectId[Px] = uint32_t(std::lround(Ids[Px]));
      }
    }
  }
  for (size_t Px = 0; Px < N; ++Px) {
    double V = Depth[Px];
    // Distances: non-positive, non-finite, and Blender's 1e10 background
    // are no surface.
    double Dp = Reciprocal
                    ? (std::isfinite(V) && V > 0 ? V : 0)
                    : (std::isfinite(V) && V > 0 && V < 1e10 ? 1 / V : 0);
    if (IdCh < 0)
      G.ObjectId[Px] = Dp > 0 ? 1 : NoObject;
    if (G.ObjectId[Px] > MaxForeignObjects)
      return Diagnostic::error(
          Path, "channel '" + Spec.channelnames[IdCh] + "': object id " +
                    std::to_string(G.ObjectId[Px]) + " exceeds the limit of " +
                    std::to_string(MaxForeignObjects));
    if (G.ObjectId[Px] == NoObject || Dp == 0) {
      G.ObjectId[Px] = NoObject;
      G.Depth[Px] = 0;
      G.NormalX[Px] = G.NormalY[Px] = G.NormalZ[Px] = 0;
      for (Plane<float> *P : Surface)
        (*P)[Px] = 0;
      continue;
    }
    if (UpwardV) {
      // t = 1 - v; the derivatives of t, if any, are ours already.
      G.T[Px] = 1 - G.T[Px];
    }
    for (Plane<float> *P : Surface)
      if (!std::isfinite((*P)[Px]))
        (*P)[Px] = 0;
    MaxId = std::max(MaxId, G.ObjectId[Px]);
    G.Depth[Px] = float(Dp);
    // Unit, facing the eye (assumed world-space, as renderers write them).
    int I = int(Px % G.Width), J = int(Px / G.Width);
    Vec3 Dir =
        sub(transformPoint(ViewInverse, {double(I), double(J), 1.0}), Eye);
    Vec3 Nv = normalize(Vec3{G.NormalX[Px], G.NormalY[Px], G.NormalZ[Px]});
    if (!isFinite(Nv))
      Nv = {0, 0, 0};
    if (dot(Nv, Dir) > 0)
      Nv = scale(Nv, -1);
    G.NormalX[Px] = float(Nv.X);
    G.NormalY[Px] = float(Nv.Y);
    G.NormalZ[Px] = float(Nv.Z);
  }
  G.Objects.resize(MaxId);
  for (uint32_t K = 0; K < MaxId; ++K) {
    ObjectGeometry &O = G.Objects[K];
    O.Name = "object" + std::to_string(K + 1);
    O.EyePosition = Eye;
    O.ViewInverse = ViewInverse;
  }
  return G;
}

} // namespace

} // namespace shaderjit
