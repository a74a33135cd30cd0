//===- PhongReference.h - Figure 1 in C++, for differential tests ---------===//
///
/// The paper's Figure 1 written directly in C++ with the same operations in
/// the same order as shaderjit.h's library, so that a correct JIT produces
/// the same doubles bit for bit.
///
//===----------------------------------------------------------------------===//
#ifndef SHADERJIT_UNITTESTS_PHONGREFERENCE_H
#define SHADERJIT_UNITTESTS_PHONGREFERENCE_H

#include <cmath>

namespace phongref {

struct V3 {
  double X, Y, Z;
};
inline V3 sub(V3 A, V3 B) { return {A.X - B.X, A.Y - B.Y, A.Z - B.Z}; }
inline V3 add(V3 A, V3 B) { return {A.X + B.X, A.Y + B.Y, A.Z + B.Z}; }
inline double dot(V3 A, V3 B) { return A.X * B.X + A.Y * B.Y + A.Z * B.Z; }
inline V3 normalize(V3 A) {
  double L = std::sqrt(dot(A, A));
  return {A.X / L, A.Y / L, A.Z / L};
}
inline V3 transVector(const double *M, V3 P) {
  double X = M[0] * P.X + M[1] * P.Y + M[2] * P.Z + M[3];
  double Y = M[4] * P.X + M[5] * P.Y + M[6] * P.Z + M[7];
  double Z = M[8] * P.X + M[9] * P.Y + M[10] * P.Z + M[11];
  double W = M[12] * P.X + M[13] * P.Y + M[14] * P.Z + M[15];
  return {X / W, Y / W, Z / W};
}

/// Params: red green blue specular ks kd ambient lx ly lz.
inline V3 phong(int I, int J, V3 Eye, V3 N, double Depth,
                const double *ViewInverse, const double *P) {
  V3 Light = {P[7], P[8], P[9]};
  V3 Rgb = {P[0], P[1], P[2]};
  V3 World = transVector(ViewInverse, {double(I), double(J), Depth});
  V3 EyeV = normalize(sub(Eye, World));
  V3 LightV = normalize(sub(Light, World));
  V3 H = normalize(add(LightV, EyeV));
  double NdotH = dot(N, H);
  double Spec = NdotH > 0 ? std::pow(NdotH, P[3]) : 0;
  double Diffuse = dot(N, LightV);
  if (Diffuse < 0)
    Diffuse = 0;
  double S = (P[5] * Diffuse + P[6]) + P[4] * Spec;
  return {Rgb.X * S, Rgb.Y * S, Rgb.Z * S};
}

} // namespace phongref

#endif
