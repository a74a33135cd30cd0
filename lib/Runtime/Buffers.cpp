//===- Buffers.cpp - Uniform blocks and colour planes ---------------------===//

#include "shaderjit/Engine.h"

namespace shaderjit {

void ColourPlanes::resize(size_t N, bool Double) {
  if (Double) {
    R.resize(N);
    G.resize(N);
    B.resize(N);
  } else {
    Rf.resize(N);
    Gf.resize(N);
    Bf.resize(N);
  }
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
  for (size_t K = 0; K < Span.size(); ++K) {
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
}

} // namespace shaderjit
