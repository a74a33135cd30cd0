//===- RenderTestUtil.h - Helpers for the Render unit tests -----*- C++ -*-===//
///
/// \file
/// A fresh temporary folder per test and small file and pixel-ray helpers.
///
//===----------------------------------------------------------------------===//
#ifndef SHADERJIT_UNITTESTS_RENDER_RENDERTESTUTIL_H
#define SHADERJIT_UNITTESTS_RENDER_RENDERTESTUTIL_H

#include "shaderjit/Diagnostic.h"
#include "shaderjit/GBuffer.h"
#include "shaderjit/Scene.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <unistd.h>

namespace shaderjit {
namespace testing {

/// A unique folder under the system temp dir, removed at the end.
class TempDir {
public:
  TempDir() {
    static std::atomic<unsigned> Counter{0};
    auto Now = std::chrono::steady_clock::now().time_since_epoch().count();
    Path = std::filesystem::temp_directory_path() /
           ("shaderjit-render-" + std::to_string(::getpid()) + "-" +
            std::to_string(Now) + "-" + std::to_string(Counter++));
    std::filesystem::create_directories(Path);
  }
  ~TempDir() {
    std::error_code Ec;
    std::filesystem::remove_all(Path, Ec);
  }
  std::string file(const std::string &Name) const {
    return (Path / Name).string();
  }
  std::string write(const std::string &Name, const std::string &Text) const {
    std::string P = file(Name);
    std::ofstream(P, std::ios::binary) << Text;
    return P;
  }
  std::filesystem::path Path;
};

/// True when some diagnostic's message contains Needle.
inline bool mentions(const std::vector<Diagnostic> &Diags,
                     const std::string &Needle) {
  for (const Diagnostic &D : Diags)
    if (D.Message.find(Needle) != std::string::npos)
      return true;
  return false;
}

/// The camera frame and pixel ray computed independently of the library,
/// straight from docs/gbuffer.md, in long double.
struct TestCamera {
  long double Eye[3], Right[3], Up[3], Fwd[3];
  long double A, B, C, E;

  TestCamera(const Camera &Cam, int W, int H) {
    long double F[3] = {(long double)Cam.LookAt.X - Cam.Eye.X,
                        (long double)Cam.LookAt.Y - Cam.Eye.Y,
                        (long double)Cam.LookAt.Z - Cam.Eye.Z};
    norm(F);
    long double U[3] = {Cam.Up.X, Cam.Up.Y, Cam.Up.Z};
    long double R[3];
    cross(F, U, R);
    norm(R);
    long double TU[3];
    cross(R, F, TU);
    for (int K = 0; K < 3; ++K) {
      Fwd[K] = F[K];
      Right[K] = R[K];
      Up[K] = TU[K];
    }
    Eye[0] = Cam.Eye.X;
    Eye[1] = Cam.Eye.Y;
    Eye[2] = Cam.Eye.Z;
    long double T =
        std::tan((long double)Cam.FovY * 3.14159265358979323846264L / 360);
    long double Aspect = (long double)W / H;
    A = 2 * T * Aspect / W;
    B = -T * Aspect;
    C = -2 * T / H;
    E = T;
  }
  /// The point at camera distance Z on the ray through pixel (I, J).
  Vec3 point(int I, int J, long double Z) const {
    long double X = A * (I + 0.5L) + B, Y = C * (J + 0.5L) + E;
    long double P[3];
    for (int K = 0; K < 3; ++K)
      P[K] = Eye[K] + Z * (Right[K] * X + Up[K] * Y + Fwd[K]);
    return {double(P[0]), double(P[1]), double(P[2])};
  }
  Vec3 dir(int I, int J) const {
    long double X = A * (I + 0.5L) + B, Y = C * (J + 0.5L) + E;
    long double D[3];
    for (int K = 0; K < 3; ++K)
      D[K] = Right[K] * X + Up[K] * Y + Fwd[K];
    return {double(D[0]), double(D[1]), double(D[2])};
  }

private:
  static void norm(long double *V) {
    long double L = std::sqrt(V[0] * V[0] + V[1] * V[1] + V[2] * V[2]);
    for (int K = 0; K < 3; ++K)
      V[K] /= L;
  }
  static void cross(const long double *A, const long double *B,
                    long double *R) {
    R[0] = A[1] * B[2] - A[2] * B[1];
    R[1] = A[2] * B[0] - A[0] * B[2];
    R[2] = A[0] * B[1] - A[1] * B[0];
  }
};

inline double distance(Vec3 A, Vec3 B) {
  return std::sqrt((A.X - B.X) * (A.X - B.X) + (A.Y - B.Y) * (A.Y - B.Y) +
                   (A.Z - B.Z) * (A.Z - B.Z));
}

inline Mat4 translateScale(Vec3 T, double S) {
  return {S, 0, 0, T.X, 0, S, 0, T.Y, 0, 0, S, T.Z, 0, 0, 0, 1};
}

} // namespace testing
} // namespace shaderjit

#endif // SHADERJIT_UNITTESTS_RENDER_RENDERTESTUTIL_H
