//===- Differential.cpp - Loader then reader against the original ---------===//
///
/// \file
/// Runs one test case through checkSpecialization: specialize, the loader
/// with V0, the reader with each V1 in turn (in place), each frame against
/// the original at the same values, bit for bit on the double colour planes
/// of every object of the fixture.
///
//===----------------------------------------------------------------------===//

#include "Differential.h"
#include "ShaderGenerator.h"

#include "shaderjit/Check.h"
#include "shaderjit/Scene.h"
#include "shaderjit/Texture.h"
#include "shaderjit/Timing.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <unistd.h>

namespace shaderjit {
namespace fuzz {

const char *volatile CurrentPhase = nullptr;
bool InjectFault = false;

size_t Fixture::pixelCount() const {
  size_t N = 0;
  for (const PixelSpan &S : Spans)
    N += S.size();
  return N;
}

bool Fixture::kernelValues(const Shader &S, const std::vector<double> &Case,
                           std::vector<double> &Out, std::string &Error) const {
  Out = Case;
  const std::vector<ParamInfo> &Ps = S.params();
  for (size_t K = 0; K < Out.size() && K < Ps.size(); ++K) {
    if (Ps[K].Type != ParamInfo::Kind::Texture)
      continue;
    double N = Out[K];
    if (N == 0)
      continue;
    if (!(N >= 1 && N <= double(ImageHandles.size()) && N == std::floor(N))) {
      Error = "texture parameter " + Ps[K].Name + " = " + std::to_string(N) +
              " names no image (0 is none, 1 to " +
              std::to_string(ImageHandles.size()) + " the fixture's)";
      return false;
    }
    Out[K] = ImageHandles[size_t(N) - 1];
  }
  return true;
}

namespace {

namespace fs = std::filesystem;

/// The fixture's images as file bytes: binary PPM and PGM (which
/// OpenImageIO reads), of different sizes, none a power of two in both
/// sides, one grey and one with 16-bit samples, each a pattern with edges
/// and gradients so that filtering and wrapping show.
std::vector<std::pair<std::string, std::string>> fixtureImages() {
  std::vector<std::pair<std::string, std::string>> Out;
  {
    std::string B = "P6\n16 16\n255\n";
    for (int Y = 0; Y < 16; ++Y)
      for (int X = 0; X < 16; ++X) {
        B += char((X * 16 + Y * 3) & 255);
        B += char(((X ^ Y) * 37) & 255);
        B += char(((X / 4 + Y / 4) % 2) * 200 + 20);
      }
    Out.push_back({"fz-rgb-16x16.ppm", B});
  }
  {
    std::string B = "P5\n7 5\n255\n";
    for (int Y = 0; Y < 5; ++Y)
      for (int X = 0; X < 7; ++X)
        B += char((X * 41 + Y * 73 + 11) % 256);
    Out.push_back({"fz-grey-7x5.pgm", B});
  }
  {
    std::string B = "P6\n24 10\n65535\n";
    for (int Y = 0; Y < 10; ++Y)
      for (int X = 0; X < 24; ++X)
        for (int C = 0; C < 3; ++C) {
          unsigned V = (unsigned(X) * 2731u + unsigned(Y) * 6553u * (C + 1) +
                        unsigned(C) * 17000u) %
                       65536u;
          B += char(V >> 8); // PNM samples are big-endian
          B += char(V & 255);
        }
    Out.push_back({"fz-rgb16-24x10.ppm", B});
  }
  return Out;
}

} // namespace

std::vector<std::string> fixtureImageNames() {
  std::vector<std::string> Names;
  for (const auto &[Name, Bytes] : fixtureImages())
    Names.push_back(Name);
  return Names;
}

Result<std::vector<std::string>> writeFixtureImages(const std::string &Folder) {
  std::error_code EC;
  fs::create_directories(Folder, EC);
  std::vector<std::string> Paths;
  for (const auto &[Name, Bytes] : fixtureImages()) {
    fs::path P = fs::path(Folder) / Name;
    std::ifstream In(P, std::ios::binary);
    std::string Have((std::istreambuf_iterator<char>(In)),
                     std::istreambuf_iterator<char>());
    if (Have != Bytes) {
      // Written aside and renamed, so that workers and jobs starting
      // together never read half a file.
      fs::path Tmp = P;
      Tmp += ".tmp-" + std::to_string(::getpid());
      {
        std::ofstream Out(Tmp, std::ios::binary | std::ios::trunc);
        Out << Bytes;
        if (!Out)
          return Diagnostic::error(Tmp.string(), "cannot write the image");
      }
      fs::rename(Tmp, P, EC);
      if (EC)
        return Diagnostic::error(P.string(),
                                 "cannot write the image: " + EC.message());
    }
    Paths.push_back(P.string());
  }
  return Paths;
}

void fillSurfaceCoordinates(GBuffer &G) {
  size_t N = G.pixelCount();
  Plane<float> *Planes[] = {&G.S, &G.T, &G.DsDx, &G.DsDy, &G.DtDx, &G.DtDy};
  bool Given = false;
  for (Plane<float> *P : Planes)
    if (P->size() == N)
      for (size_t K = 0; K < N && !Given; ++K)
        Given = G.ObjectId[K] != NoObject && (*P)[K] != 0.0f;
  if (Given)
    return;
  for (Plane<float> *P : Planes)
    P->assign(N, 0.0f);
  double W = std::max(G.Width, 1), H = std::max(G.Height, 1);
  for (size_t K = 0; K < N; ++K) {
    uint32_t Id = G.ObjectId[K];
    if (Id == NoObject)
      continue;
    // (u, v) in [0, 1] across the image at the pixel's centre; per object
    // s = a0 + a1 u + a2 v + a3 u v and t likewise, so that the images
    // repeat a few times and the derivatives vary over the object.
    double U = (double(K % size_t(G.Width)) + 0.5) / W;
    double V = (double(K / size_t(G.Width)) + 0.5) / H;
    double A0 = 0.1 * Id, A1 = 2.0 + Id, A2 = 0.3 * (Id % 3) - 0.3,
           A3 = 0.5 * (Id % 2);
    double B0 = 0.05 * Id, B1 = 0.2 * ((Id + 1) % 3) - 0.2, B2 = 1.5 + 0.5 * Id,
           B3 = -0.4 * (Id % 2);
    G.S[K] = float(A0 + A1 * U + A2 * V + A3 * U * V);
    G.T[K] = float(B0 + B1 * U + B2 * V + B3 * U * V);
    G.DsDx[K] = float((A1 + A3 * V) / W);
    G.DsDy[K] = float((A2 + A3 * U) / H);
    G.DtDx[K] = float((B1 + B3 * V) / W);
    G.DtDy[K] = float((B2 + B3 * U) / H);
  }
}

Result<Fixture> makeFixture(int Width, int Height,
                            const std::string &ImageFolder) {
  auto G = renderGBuffer(defaultScene(), Width, Height);
  if (!G)
    return G.diagnostics();
  Fixture F;
  F.G = G.take();
  fillSurfaceCoordinates(F.G);
  for (size_t K = 0; K < F.G.Objects.size(); ++K)
    F.Spans.push_back(gatherPixels(F.G, uint32_t(K + 1)));
  std::string Folder = ImageFolder;
  if (Folder.empty()) {
    std::error_code EC;
    Folder = (fs::temp_directory_path(EC) /
              ("shaderjit-fuzz-images-" + std::to_string(::getuid())))
                 .string();
  }
  auto Files = writeFixtureImages(Folder);
  if (!Files)
    return Files.diagnostics();
  for (const std::string &File : *Files) {
    auto H = bindTexture(File);
    if (!H)
      return H.diagnostics();
    F.ImageFiles.push_back(File);
    F.ImageHandles.push_back(*H);
  }
  return F;
}

double randomValue(const ParamInfo &P, Random &R) {
  if (P.Type == ParamInfo::Kind::Texture)
    return double(R.below(NumFixtureImages + 1));
  unsigned K = unsigned(R.below(20));
  return P.at(K == 0 ? 0.0 : K == 1 ? 1.0 : R.unit());
}

TestCase makeCase(const Shader &S, const std::vector<std::string> &Set,
                  unsigned NumReaders, Random &R) {
  TestCase C;
  C.Set = Set;
  const std::vector<ParamInfo> &Ps = S.params();
  for (const ParamInfo &P : Ps)
    C.V0.push_back(randomValue(P, R));
  std::vector<double> Base = C.V0;
  for (const std::string &Name : Set) {
    int K = S.findParam(Name);
    C.V0[size_t(K)] = randomValue(Ps[size_t(K)], R);
  }
  for (unsigned N = 0; N < NumReaders; ++N) {
    std::vector<double> V = Base;
    for (const std::string &Name : Set) {
      int K = S.findParam(Name);
      V[size_t(K)] = randomValue(Ps[size_t(K)], R);
    }
    C.V1.push_back(std::move(V));
  }
  return C;
}

const char *verdictName(Verdict V) {
  switch (V) {
  case Verdict::Pass:
    return "pass";
  case Verdict::Mismatch:
    return "mismatch";
  case Verdict::SpecializeError:
    return "specialize-error";
  case Verdict::OriginalError:
    return "original-error";
  case Verdict::RunError:
    return "run-error";
  }
  return "?";
}

namespace {

std::string hexDouble(double D) {
  uint64_t Bits;
  std::memcpy(&Bits, &D, 8);
  char Buf[96];
  std::snprintf(Buf, sizeof(Buf), "%.17g (0x%016llx)", D,
                (unsigned long long)Bits);
  return Buf;
}

std::string describe(const MismatchInfo &M) {
  std::ostringstream OS;
  OS << "object " << M.Object + 1 << " (" << M.ObjectName << "), ";
  if (M.Loader)
    OS << "the loader's frame";
  else
    OS << "reader " << M.Reader;
  OS << ": " << M.Differing << " of " << M.Pixels << " pixels differ"
     << (M.NaNOnly ? " (NaN payloads only)" : "") << "; first at (i, j) = ("
     << M.I << ", " << M.J << ")\n";
  const char *C = "rgb";
  for (int K = 0; K < 3; ++K)
    if (std::memcmp(&M.Want[K], &M.Got[K], 8))
      OS << "  " << C[K] << ": original " << hexDouble(M.Want[K])
         << ", loader+reader " << hexDouble(M.Got[K]) << "\n";
  return OS.str();
}

/// A specialization seen through the fuzzer: each kernel run names its
/// phase for the crash handler, and under --self-test the reader's red
/// channel is corrupted.
class ObservedSpecialization : public Specialization {
public:
  ObservedSpecialization(const Specialization &Sp, bool Corrupt)
      : Sp(Sp), Corrupt(Corrupt) {}
  const SpecializationInfo &info() const override { return Sp.info(); }
  Status runLoader(const PixelSpan &Span, const std::vector<double> &U,
                   CacheBuffer &Cache, ColourPlanes &Out) const override {
    CurrentPhase = "loader";
    return Sp.runLoader(Span, U, Cache, Out);
  }
  Status runReader(const PixelSpan &Span, const std::vector<double> &U,
                   const CacheBuffer &Cache, ColourPlanes &Out) const override {
    CurrentPhase = "reader";
    Status St = Sp.runReader(Span, U, Cache, Out);
    if (St && Corrupt)
      for (double &R : Out.R) {
        uint64_t Bits;
        std::memcpy(&Bits, &R, 8);
        Bits ^= 1;
        std::memcpy(&R, &Bits, 8);
      }
    return St;
  }

private:
  const Specialization &Sp;
  bool Corrupt;
};

class ObservedOriginal : public OriginalKernel {
public:
  explicit ObservedOriginal(const OriginalKernel &K) : K(K) {}
  Status run(const PixelSpan &Span, const std::vector<double> &U,
             ColourPlanes &Out) const override {
    CurrentPhase = "original";
    return K.run(Span, U, Out);
  }
  const SpecializeTimings &timings() const override { return K.timings(); }

private:
  const OriginalKernel &K;
};

} // namespace

CaseResult runCase(const Shader &S, const OriginalKernel &Orig,
                   const TestCase &C, const Fixture &F) {
  CaseResult Res;
  SpecializeOptions Opts;
  Opts.Kernel.DoubleOutput = true;
  Stopwatch T0;
  CurrentPhase = "specialize";
  auto Spec = specialize(S, C.Set, Opts);
  CurrentPhase = nullptr;
  Stopwatch T1;
  Res.SpecializeSeconds = T0.seconds();
  if (!Spec) {
    Res.V = Verdict::SpecializeError;
    Res.Message = Spec.message();
    return Res;
  }
  Res.Unspecialized = (*Spec)->info().Unspecialized;
  Res.Reason = (*Spec)->info().Reason;
  Res.CacheBytes = (*Spec)->info().BytesPerPixel;
  Res.CacheSlots = unsigned((*Spec)->info().Slots.size());
  ObservedSpecialization Sp(**Spec, InjectFault && S.source().find("noise(") !=
                                                       std::string::npos);
  ObservedOriginal O(Orig);
  std::vector<double> V0;
  std::vector<std::vector<double>> V1(C.V1.size());
  std::string Error;
  bool ValuesOk = F.kernelValues(S, C.V0, V0, Error);
  for (size_t K = 0; K < C.V1.size() && ValuesOk; ++K)
    ValuesOk = F.kernelValues(S, C.V1[K], V1[K], Error);
  if (!ValuesOk) {
    Res.V = Verdict::RunError;
    Res.Message = Error;
    return Res;
  }
  for (size_t Obj = 0; Obj < F.Spans.size(); ++Obj) {
    const PixelSpan &Span = F.Spans[Obj];
    if (Span.size() == 0)
      continue;
    const ObjectGeometry &Geo = F.G.Objects[Obj];
    auto Check = checkSpecialization(Sp, O, Span, Geo, V0, V1);
    if (!Check) {
      Res.V = Verdict::RunError;
      Res.Message = "object " + std::to_string(Obj + 1) + " (" + Geo.Name +
                    "): " + Check.message();
      break;
    }
    std::vector<const PlaneDifference *> Frames = {&Check->Loader};
    for (const PlaneDifference &D : Check->Readers)
      Frames.push_back(&D);
    for (size_t K = 0; K < Frames.size(); ++K) {
      const PlaneDifference &D = *Frames[K];
      Res.Comparisons += D.Pixels;
      if (D.exact() || Res.V != Verdict::Pass)
        continue;
      MismatchInfo M;
      M.Object = Obj;
      M.ObjectName = Geo.Name;
      M.Loader = K == 0;
      M.Reader = K == 0 ? 0 : K - 1;
      M.Pixels = D.Pixels;
      M.Differing = D.Differing;
      M.FirstPixel = D.First;
      M.I = Span.I[D.First];
      M.J = Span.J[D.First];
      std::memcpy(M.Want, D.Want, sizeof(M.Want));
      std::memcpy(M.Got, D.Got, sizeof(M.Got));
      M.NaNOnly = D.NaNOnly;
      Res.V = Verdict::Mismatch;
      Res.First = M;
      Res.Message = describe(M);
    }
    if (Res.V != Verdict::Pass)
      break;
  }
  CurrentPhase = nullptr;
  Res.RunSeconds = T1.seconds();
  return Res;
}

CaseResult runSource(const std::string &Source, const std::string &Name,
                     const TestCase &C, const Fixture &F,
                     std::vector<std::string> *ParamNames) {
  CaseResult Res;
  Res.V = Verdict::OriginalError;
  auto S = Shader::compileSource(Source, Name);
  if (!S) {
    Res.Message = S.message();
    return Res;
  }
  const std::vector<ParamInfo> &Ps = (*S)->params();
  if (Ps.size() != C.V0.size()) {
    Res.Message = "the shader's parameters do not match the case";
    return Res;
  }
  for (const std::vector<double> &V : C.V1)
    if (V.size() != Ps.size()) {
      Res.Message = "the shader's parameters do not match the case";
      return Res;
    }
  if (ParamNames) {
    for (size_t K = 0; K < Ps.size(); ++K)
      if (K >= ParamNames->size() || (*ParamNames)[K] != Ps[K].Name) {
        Res.Message = "the shader's parameters do not match the case";
        return Res;
      }
  }
  for (const std::string &P : C.Set)
    if ((*S)->findParam(P) < 0) {
      Res.Message = "the case's parameter " + P + " is not in the shader";
      return Res;
    }
  KernelConfig KC;
  KC.DoubleOutput = true;
  auto Orig = compileOriginal(**S, KC);
  if (!Orig) {
    Res.Message = Orig.message();
    return Res;
  }
  return runCase(**S, **Orig, C, F);
}

namespace {

std::string joinValues(const std::vector<double> &V) {
  std::string S;
  char Buf[64];
  for (double D : V) {
    std::snprintf(Buf, sizeof(Buf), "%s%.17g", S.empty() ? "" : " ", D);
    S += Buf;
  }
  return S;
}

} // namespace

std::string formatValues(const std::vector<ParamInfo> &Params,
                         const std::vector<double> &V) {
  std::string S;
  char Buf[96];
  for (size_t K = 0; K < V.size() && K < Params.size(); ++K) {
    // A Texture's value numbers a fixture image.
    if (Params[K].Type == ParamInfo::Kind::Texture && V[K] == 0) {
      S += (S.empty() ? "" : " ") + Params[K].Name + "=none";
      continue;
    }
    if (Params[K].Type == ParamInfo::Kind::Texture) {
      std::snprintf(Buf, sizeof(Buf), "%s%s=image%.17g", S.empty() ? "" : " ",
                    Params[K].Name.c_str(), V[K]);
      S += Buf;
      continue;
    }
    std::snprintf(Buf, sizeof(Buf), "%s%s=%.17g", S.empty() ? "" : " ",
                  Params[K].Name.c_str(), V[K]);
    S += Buf;
  }
  return S;
}

std::string formatCase(const TestCase &C, const std::vector<ParamInfo> &Params,
                       int Width, int Height) {
  std::string S;
  S += " * @fuzz size " + std::to_string(Width) + " " + std::to_string(Height) +
       "\n";
  S += " * @fuzz set";
  for (const std::string &P : C.Set)
    S += " " + P;
  S += "\n";
  S += " * @fuzz params";
  for (const ParamInfo &P : Params)
    S += " " + P.Name;
  S += "\n";
  S += " * @fuzz v0 " + joinValues(C.V0) + "\n";
  for (const std::vector<double> &V : C.V1)
    S += " * @fuzz v1 " + joinValues(V) + "\n";
  return S;
}

bool parseCase(const std::string &Source, TestCase &C, int &Width, int &Height,
               std::string &Error) {
  C = TestCase();
  Width = Height = 0;
  std::istringstream In(Source);
  std::string Line;
  bool HasSet = false, HasV0 = false;
  while (std::getline(In, Line)) {
    size_t At = Line.find("@fuzz ");
    if (At == std::string::npos)
      continue;
    std::istringstream Fields(Line.substr(At + 6));
    std::string Key;
    Fields >> Key;
    if (Key == "size") {
      Fields >> Width >> Height;
    } else if (Key == "set") {
      std::string P;
      while (Fields >> P)
        C.Set.push_back(P);
      HasSet = true;
    } else if (Key == "v0" || Key == "v1") {
      std::vector<double> V;
      std::string Tok;
      while (Fields >> Tok) {
        char *End = nullptr;
        double D = std::strtod(Tok.c_str(), &End);
        if (!End || *End) {
          Error = "bad value '" + Tok + "' in: " + Line;
          return false;
        }
        V.push_back(D);
      }
      if (Key == "v0") {
        C.V0 = V;
        HasV0 = true;
      } else {
        C.V1.push_back(V);
      }
    }
    // "params" is informational.
  }
  if (!HasSet || C.Set.empty() || !HasV0 || C.V1.empty()) {
    Error = "no complete @fuzz case (set, v0 and at least one v1)";
    return false;
  }
  if (Width <= 0 || Height <= 0) {
    Width = 64;
    Height = 48;
  }
  return true;
}

} // namespace fuzz
} // namespace shaderjit
