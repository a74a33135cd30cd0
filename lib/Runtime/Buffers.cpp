//===- Buffers.cpp - Uniform blocks and colour planes ---------------------===//

#include "shaderjit/Engine.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

namespace shaderjit {

void ColourPlanes::resize(size_t N, bool Double) {
  // Planes reused across frames keep their memory; only one kind is ever
  // non-empty, which is how scatterColours tells them apart.
  for (auto *V : {&R, &G, &B})
    Double ? V->resize(N) : V->clear();
  for (auto *V : {&Rf, &Gf, &Bf})
    Double ? V->clear() : V->resize(N);
}

std::vector<double> makeUniforms(const ObjectGeometry &Geometry,
                                 const std::vector<double> &Params) {
  std::vector<double> U = {Geometry.EyePosition.X, Geometry.EyePosition.Y,
                           Geometry.EyePosition.Z};
  for (const Mat4 *M :
       {&Geometry.ViewInverse, &Geometry.ModelInverse, &Geometry.ShadeInverse})
    U.insert(U.end(), M->begin(), M->end());
  U.insert(U.end(), Params.begin(), Params.end());
  return U;
}

void scatterColours(const PixelSpan &Span, const ColourPlanes &C, int Width,
                    std::vector<float> &RGB) {
  (void)Width;
  bool Double = !C.R.empty() || C.Rf.empty();
  // Span pixels are distinct, so chunks write disjoint pixels.
  tbb::parallel_for(tbb::blocked_range<size_t>(0, Span.size(), 32768),
                    [&](const tbb::blocked_range<size_t> &Chunk) {
                      for (size_t K = Chunk.begin(); K != Chunk.end(); ++K) {
                        float *Px = &RGB[size_t(Span.PixelIndex[K]) * 3];
                        if (Double) {
                          Px[0] = float(C.R[K]);
                          Px[1] = float(C.G[K]);
                          Px[2] = float(C.B[K]);
                        } else {
                          Px[0] = C.Rf[K];
                          Px[1] = C.Gf[K];
                          Px[2] = C.Bf[K];
                        }
                      }
                    });
}

} // namespace shaderjit
