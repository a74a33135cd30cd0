//===- Verify.cpp - shaderjit verify: the differential check --------------===//
///
/// \file
/// For a user's shader on a scene's geometry (every object's pixels): for
/// each parameter set, run the loader with random values V0 and the reader
/// with random values V1 of the set, and compare with the unspecialized
/// shader at V1, colour by colour in double precision. In exact mode any
/// difference is a failure; in fast mode the maximum error is reported.
///
//===----------------------------------------------------------------------===//

#include "Commands.h"

#include "shaderjit/Engine.h"
#include "shaderjit/Session.h"

#include <cmath>
#include <cstdio>
#include <cstring>
#include <random>

namespace shaderjit {
namespace tool {

namespace {

double randomValue(const ParamInfo &P, std::mt19937 &Rng) {
  double Lo = P.HasRange ? P.Min : P.Default - 1;
  double Hi = P.HasRange ? P.Max : P.Default + 1;
  double V = std::uniform_real_distribution<double>(Lo, Hi)(Rng);
  return P.Type == ParamInfo::Kind::Int ? std::round(V) : V;
}

struct Comparison {
  size_t Pixels = 0, Mismatches = 0;
  double MaxAbs = 0;
  size_t FirstBad = SIZE_MAX;
};

void compare(const ColourPlanes &Got, const ColourPlanes &Want,
             Comparison &C) {
  for (size_t K = 0; K < Want.R.size(); ++K) {
    const double G[3] = {Got.R[K], Got.G[K], Got.B[K]};
    const double W[3] = {Want.R[K], Want.G[K], Want.B[K]};
    bool Same = std::memcmp(G, W, sizeof(G)) == 0;
    for (int Ch = 0; Ch < 3; ++Ch)
      if (std::isfinite(G[Ch]) && std::isfinite(W[Ch]))
        C.MaxAbs = std::max(C.MaxAbs, std::fabs(G[Ch] - W[Ch]));
      else if (std::isnan(G[Ch]) != std::isnan(W[Ch]))
        C.MaxAbs = INFINITY;
    if (!Same) {
      ++C.Mismatches;
      if (C.FirstBad == SIZE_MAX)
        C.FirstBad = K;
    }
  }
  C.Pixels += Want.R.size();
}

} // namespace

int runVerify(const VerifyOptions &O) {
  auto Sh = Shader::compileFile(O.ShaderPath);
  if (!Sh)
    return fail(Sh.diagnostics());
  printWarnings(**Sh);
  const Shader &S = **Sh;
  if (S.params().empty())
    return fail({Diagnostic::error(O.ShaderPath,
                                   "the shader has no control parameters")});
  auto Sc = loadSceneOrDefault(O.ScenePath);
  if (!Sc)
    return fail(Sc.diagnostics());
  auto G = renderGBuffer(*Sc);
  if (!G)
    return fail(G.diagnostics());

  std::vector<std::vector<std::string>> Sets;
  if (!O.Params.empty()) {
    Sets.push_back(splitList(O.Params));
  } else {
    for (const ParamInfo &P : S.params())
      Sets.push_back({P.Name});
  }
  std::mt19937 Rng(O.Seed);
  for (int K = 0; K < O.RandomSets; ++K) {
    std::vector<std::string> Set;
    for (const ParamInfo &P : S.params())
      if (Rng() % 3 == 0)
        Set.push_back(P.Name);
    if (Set.empty())
      Set.push_back(S.params()[Rng() % S.params().size()].Name);
    Sets.push_back(Set);
  }

  KernelConfig Exact;
  Exact.DoubleOutput = true;
  auto Original = compileOriginal(S, Exact);
  if (!Original)
    return fail(Original.diagnostics());
  std::vector<PixelSpan> Spans;
  for (size_t Obj = 0; Obj < G->Objects.size(); ++Obj)
    Spans.push_back(gatherPixels(*G, uint32_t(Obj + 1)));

  printf("verify %s (%s mode) on %zu objects, %d samples per set\n",
         S.name().c_str(), O.Fast ? "fast" : "exact", G->Objects.size(),
         O.Samples);
  bool AllOk = true;
  for (const std::vector<std::string> &Set : Sets) {
    SpecializeOptions Opts;
    Opts.Kernel.DoubleOutput = true;
    Opts.Kernel.Fast = O.Fast;
    auto Spec = specialize(S, Set, Opts);
    if (!Spec)
      return fail(Spec.diagnostics());
    Comparison C;
    for (size_t Obj = 0; Obj < Spans.size(); ++Obj) {
      const PixelSpan &Span = Spans[Obj];
      CacheBuffer Cache = (*Spec)->allocateCache(Span.size());
      for (int Sample = 0; Sample < O.Samples; ++Sample) {
        std::vector<double> V0 = S.defaultValues(), V1 = V0;
        for (const std::string &N : Set) {
          int K = S.findParam(N);
          V0[K] = randomValue(S.params()[K], Rng);
          V1[K] = randomValue(S.params()[K], Rng);
        }
        ColourPlanes Got, Want;
        for (Status St :
             {(*Spec)->runLoader(Span, makeUniforms(G->Objects[Obj], V0),
                                 Cache),
              (*Spec)->runReader(Span, makeUniforms(G->Objects[Obj], V1),
                                 Cache, Got),
              (*Original)->run(Span, makeUniforms(G->Objects[Obj], V1), Want)})
          if (!St)
            return fail(St.diagnostics());
        size_t Before = C.FirstBad;
        compare(Got, Want, C);
        if (Before == SIZE_MAX && C.FirstBad != SIZE_MAX) {
          size_t K = C.FirstBad;
          printf("  first difference: object %zu pixel (%d, %d): reader "
                 "(%.17g, %.17g, %.17g), original (%.17g, %.17g, %.17g)\n",
                 Obj, Span.I[K], Span.J[K], Got.R[K], Got.G[K], Got.B[K],
                 Want.R[K], Want.G[K], Want.B[K]);
          C.FirstBad = 0; // reported
        }
      }
    }
    std::string Name;
    for (const std::string &N : Set)
      Name += (Name.empty() ? "" : ",") + N;
    bool Ok = O.Fast || C.Mismatches == 0;
    AllOk &= Ok;
    if (O.Fast)
      printf("  %-28s %zu pixel samples, max error %.3g (%zu differ)\n",
             Name.c_str(), C.Pixels, C.MaxAbs, C.Mismatches);
    else
      printf("  %-28s %s: %zu pixel samples, %zu differ%s\n", Name.c_str(),
             Ok ? "verified" : "MISMATCH", C.Pixels, C.Mismatches,
             (*Spec)->info().Unspecialized ? " (not split)" : "");
  }
  printf("%s\n", AllOk ? "ok" : "FAILED: loader and reader differ from the "
                                "original shader");
  return AllOk ? 0 : 1;
}

} // namespace tool
} // namespace shaderjit
