//===- Differential.cpp - Loader then reader against the original ---------===//
///
/// \file
/// Runs one test case: specialize, loader with V0, reader with each V1, the
/// original with each V1, and a bit-for-bit comparison of the double colour
/// planes on every object of the fixture.
///
//===----------------------------------------------------------------------===//

#include "Differential.h"
#include "ShaderGenerator.h"

#include "shaderjit/Scene.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <sstream>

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

Result<Fixture> makeFixture(int Width, int Height) {
  auto G = renderGBuffer(defaultScene(), Width, Height);
  if (!G)
    return G.diagnostics();
  Fixture F;
  F.G = G.take();
  for (size_t K = 0; K < F.G.Objects.size(); ++K)
    F.Spans.push_back(gatherPixels(F.G, uint32_t(K + 1)));
  return F;
}

double randomValue(const ParamInfo &P, Random &R) {
  double Lo = P.HasRange ? P.Min : P.Default - 1;
  double Hi = P.HasRange ? P.Max : P.Default + 1;
  double V;
  unsigned K = unsigned(R.below(20));
  if (K == 0)
    V = Lo;
  else if (K == 1)
    V = Hi;
  else
    V = Lo + (Hi - Lo) * R.unit();
  if (P.Type == ParamInfo::Kind::Int)
    V = std::round(V) + 0.0; // no -0
  return V;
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

bool sameBits(double A, double B) { return std::memcmp(&A, &B, 8) == 0; }

std::string describe(const MismatchInfo &M) {
  std::ostringstream OS;
  OS << "object " << M.Object + 1 << " (" << M.ObjectName << "), reader "
     << M.Reader << ": " << M.Differing << " of " << M.Pixels
     << " pixels differ" << (M.NaNOnly ? " (NaN payloads only)" : "")
     << "; first at (i, j) = (" << M.I << ", " << M.J << ")\n";
  const char *C = "rgb";
  for (int K = 0; K < 3; ++K)
    if (!sameBits(M.Want[K], M.Got[K]))
      OS << "  " << C[K] << ": original " << hexDouble(M.Want[K])
         << ", loader+reader " << hexDouble(M.Got[K]) << "\n";
  return OS.str();
}

} // namespace

CaseResult runCase(const Shader &S, const OriginalKernel &Orig,
                   const TestCase &C, const Fixture &F) {
  CaseResult Res;
  SpecializeOptions Opts;
  Opts.Kernel.DoubleOutput = true;
  auto T0 = std::chrono::steady_clock::now();
  CurrentPhase = "specialize";
  auto Spec = specialize(S, C.Set, Opts);
  CurrentPhase = nullptr;
  auto T1 = std::chrono::steady_clock::now();
  Res.SpecializeSeconds = std::chrono::duration<double>(T1 - T0).count();
  if (!Spec) {
    Res.V = Verdict::SpecializeError;
    Res.Message = Spec.message();
    return Res;
  }
  const Specialization &Sp = **Spec;
  Res.Unspecialized = Sp.info().Unspecialized;
  Res.Reason = Sp.info().Reason;
  Res.CacheBytes = Sp.info().BytesPerPixel;
  Res.CacheSlots = unsigned(Sp.info().Slots.size());
  for (size_t Obj = 0; Obj < F.Spans.size(); ++Obj) {
    const PixelSpan &Span = F.Spans[Obj];
    if (Span.size() == 0)
      continue;
    const ObjectGeometry &Geo = F.G.Objects[Obj];
    auto RunError = [&](const char *What, const Status &St) {
      Res.V = Verdict::RunError;
      Res.Message = std::string(What) + " on object " +
                    std::to_string(Obj + 1) + " (" + Geo.Name +
                    ") failed:\n" + St.message();
    };
    CurrentPhase = "loader";
    auto Cache = Sp.tryAllocateCache(Span.size());
    if (!Cache) {
      RunError("allocating the cache", Status(Cache.diagnostics()));
      break;
    }
    if (Status St = Sp.runLoader(Span, makeUniforms(Geo, C.V0), *Cache);
        !St) {
      RunError("the loader", St);
      break;
    }
    for (size_t Rd = 0; Rd < C.V1.size(); ++Rd) {
      std::vector<double> U = makeUniforms(Geo, C.V1[Rd]);
      ColourPlanes Got, Want;
      CurrentPhase = "reader";
      if (Status St = Sp.runReader(Span, U, *Cache, Got); !St) {
        RunError("the reader", St);
        break;
      }
      if (InjectFault && S.source().find("noise(") != std::string::npos)
        for (double &R : Got.R) {
          uint64_t Bits;
          std::memcpy(&Bits, &R, 8);
          Bits ^= 1;
          std::memcpy(&R, &Bits, 8);
        }
      CurrentPhase = "original";
      if (Status St = Orig.run(Span, U, Want); !St) {
        RunError("the original", St);
        break;
      }
      Res.Comparisons += Span.size();
      MismatchInfo M;
      for (size_t P = 0; P < Span.size(); ++P) {
        double W[3] = {Want.R[P], Want.G[P], Want.B[P]};
        double G[3] = {Got.R[P], Got.G[P], Got.B[P]};
        bool Differs = false;
        for (int K = 0; K < 3; ++K)
          if (!sameBits(W[K], G[K])) {
            Differs = true;
            if (!(std::isnan(W[K]) && std::isnan(G[K])))
              M.NaNOnly = false;
          }
        if (!Differs)
          continue;
        if (M.Differing++ == 0) {
          M.FirstPixel = P;
          M.I = Span.I[P];
          M.J = Span.J[P];
          std::memcpy(M.Want, W, sizeof(W));
          std::memcpy(M.Got, G, sizeof(G));
        }
      }
      if (M.Differing && Res.V == Verdict::Pass) {
        M.Object = Obj;
        M.ObjectName = Geo.Name;
        M.Reader = Rd;
        M.Pixels = Span.size();
        Res.V = Verdict::Mismatch;
        Res.First = M;
        Res.Message = describe(M);
      }
    }
    if (Res.V != Verdict::Pass)
      break;
  }
  CurrentPhase = nullptr;
  Res.RunSeconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - T1)
          .count();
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

bool parseCase(const std::string &Source, TestCase &C, int &Width,
               int &Height, std::string &Error) {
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
