//===- shaderjit/Engine.h - Compiling and running pixel kernels -*- C++ -*-===//
///
/// \file
/// The engine turns a Shader into JIT-compiled pixel kernels: the original
/// (unspecialized) shader, and for any set of control parameters a cache
/// loader and cache reader (the paper's section 3). Kernels run over an
/// object's compacted pixel span in parallel chunks.
///
//===----------------------------------------------------------------------===//
#ifndef SHADERJIT_ENGINE_H
#define SHADERJIT_ENGINE_H

#include "shaderjit/Diagnostic.h"
#include "shaderjit/GBuffer.h"
#include "shaderjit/Shader.h"

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace shaderjit {

enum class MathMode;

/// How kernels are compiled.
struct KernelConfig {
  /// Exact (default) keeps loader-then-reader bit-identical to the original;
  /// Fast uses vector math and contraction.
  bool Fast = false;
  /// Write double colours (the verifier compares unrounded values).
  bool DoubleOutput = false;
};

/// Colour planes of a span, float or double per KernelConfig::DoubleOutput.
struct ColourPlanes {
  std::vector<double> R, G, B;  ///< DoubleOutput
  std::vector<float> Rf, Gf, Bf;  ///< float output
  void resize(size_t N, bool Double);
};

/// The uniform block a kernel reads: eye position, the three inverse
/// matrices, then the control parameter values.
std::vector<double> makeUniforms(const ObjectGeometry &Geometry,
                                 const std::vector<double> &Params);

/// Seconds per specialization phase.
struct SpecializeTimings {
  double Analysis = 0; ///< Dependence, caching, splitting, slot allocation.
  double Optimize = 0; ///< The O3 pipeline.
  double Link = 0;     ///< Code generation and JIT link.
};

/// A compiled unspecialized shader.
class OriginalKernel {
public:
  virtual ~OriginalKernel() = default;
  /// Shades every pixel of Span into Out (resized to the span).
  virtual void run(const PixelSpan &Span, const std::vector<double> &Uniforms,
                   ColourPlanes &Out) const = 0;
  virtual const SpecializeTimings &timings() const = 0;
};

/// Compiles the unspecialized shader with the process's JIT.
Result<std::shared_ptr<const OriginalKernel>>
compileOriginal(const Shader &S, const KernelConfig &Config = {});

/// Scatters a span's colours into an RGB image (three floats per pixel).
void scatterColours(const PixelSpan &Span, const ColourPlanes &C, int Width,
                    std::vector<float> &RGB);

} // namespace shaderjit

#endif // SHADERJIT_ENGINE_H
