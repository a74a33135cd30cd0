//===- Check.cpp - The specialization invariant, checked
//-------------------===//

#include "shaderjit/Check.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <type_traits>

namespace shaderjit {

namespace {

/// The distance in representable values between two finite numbers of the
/// same type: their bit patterns mapped to a monotonic integer line.
template <typename Float, typename Int> double ulpDistance(Float A, Float B) {
  auto Key = [](Float X) {
    Int Bits;
    std::memcpy(&Bits, &X, sizeof(X));
    return Bits < 0 ? std::numeric_limits<Int>::min() - Bits : Bits;
  };
  // In integers: a double would round the keys' low bits away.
  using UInt = std::make_unsigned_t<Int>;
  Int KA = Key(A), KB = Key(B);
  return double(KA > KB ? UInt(KA) - UInt(KB) : UInt(KB) - UInt(KA));
}

template <typename Float, typename Int>
void compareChannels(const Plane<Float> *Want[3], const Plane<Float> *Got[3],
                     PlaneDifference &D) {
  size_t N = Want[0]->size();
  D.Pixels = N;
  for (size_t K = 0; K < N; ++K) {
    bool Differs = false;
    for (int Ch = 0; Ch < 3; ++Ch) {
      Float W = (*Want[Ch])[K], G = (*Got[Ch])[K];
      if (std::memcmp(&W, &G, sizeof(W)) == 0)
        continue;
      Differs = true;
      bool NW = std::isnan(W), NG = std::isnan(G);
      D.NaNOnly &= NW && NG;
      if (NW || NG) {
        if (NW != NG)
          D.MaxAbsError = D.MaxUlpError = INFINITY;
        continue;
      }
      D.MaxAbsError = std::max(D.MaxAbsError, std::fabs(double(W) - double(G)));
      D.MaxUlpError = std::max(D.MaxUlpError, ulpDistance<Float, Int>(W, G));
    }
    if (Differs && D.Differing++ == 0) {
      D.First = K;
      for (int Ch = 0; Ch < 3; ++Ch) {
        D.Want[Ch] = double((*Want[Ch])[K]);
        D.Got[Ch] = double((*Got[Ch])[K]);
      }
    }
  }
}

} // namespace

void PlaneDifference::add(const PlaneDifference &O) {
  if (!Differing && O.Differing) {
    First = O.First;
    std::memcpy(Want, O.Want, sizeof(Want));
    std::memcpy(Got, O.Got, sizeof(Got));
  }
  Pixels += O.Pixels;
  Differing += O.Differing;
  NaNOnly &= O.NaNOnly;
  MaxAbsError = std::max(MaxAbsError, O.MaxAbsError);
  MaxUlpError = std::max(MaxUlpError, O.MaxUlpError);
}

PlaneDifference comparePlanes(const ColourPlanes &Want,
                              const ColourPlanes &Got) {
  PlaneDifference D;
  bool Double = !Want.R.empty();
  size_t N = Double ? Want.R.size() : Want.Rf.size();
  if ((Double ? Got.R.size() : Got.Rf.size()) != N) {
    // Planes of another size or type: every pixel counts as differing.
    D.Pixels = D.Differing = N;
    D.NaNOnly = false;
    D.First = 0;
    D.MaxAbsError = D.MaxUlpError = INFINITY;
    return D;
  }
  if (Double) {
    const Plane<double> *W[3] = {&Want.R, &Want.G, &Want.B};
    const Plane<double> *G[3] = {&Got.R, &Got.G, &Got.B};
    compareChannels<double, int64_t>(W, G, D);
  } else {
    const Plane<float> *W[3] = {&Want.Rf, &Want.Gf, &Want.Bf};
    const Plane<float> *G[3] = {&Got.Rf, &Got.Gf, &Got.Bf};
    compareChannels<float, int32_t>(W, G, D);
  }
  return D;
}

PlaneDifference SpecializationCheck::total() const {
  PlaneDifference T = Loader;
  for (const PlaneDifference &R : Readers)
    T.add(R);
  return T;
}

Result<SpecializationCheck>
checkSpecialization(const Specialization &Sp, const OriginalKernel &Original,
                    const PixelSpan &Span, const ObjectGeometry &Geometry,
                    const std::vector<double> &Loaded,
                    const std::vector<std::vector<double>> &Moves) {
  auto Failed = [](const char *What, Status St) {
    std::vector<Diagnostic> D = St.diagnostics();
    if (!D.empty())
      D.front().Message = std::string(What) + ": " + D.front().Message;
    return Result<SpecializationCheck>(std::move(D));
  };
  Result<CacheBuffer> Cache = Sp.tryAllocateCache(Span.size());
  if (!Cache)
    return Cache.diagnostics();
  SpecializationCheck C;
  ColourPlanes Got, Want;
  std::vector<double> U = makeUniforms(Geometry, Loaded);
  if (Status St = Sp.runLoader(Span, U, *Cache, Got); !St)
    return Failed("the loader", St);
  if (Status St = Original.run(Span, U, Want); !St)
    return Failed("the original shader", St);
  C.Loader = comparePlanes(Want, Got);
  for (const std::vector<double> &V : Moves) {
    U = makeUniforms(Geometry, V);
    if (Status St = Sp.runReader(Span, U, *Cache, Got); !St)
      return Failed("the reader", St);
    if (Status St = Original.run(Span, U, Want); !St)
      return Failed("the original shader", St);
    C.Readers.push_back(comparePlanes(Want, Got));
  }
  return C;
}

} // namespace shaderjit
