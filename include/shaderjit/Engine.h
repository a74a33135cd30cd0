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
  /// Fast allows contraction into fused multiply-adds.
  bool Fast = false;
  /// Write double colours (the verifier compares unrounded values).
  bool DoubleOutput = false;
  /// Let the specializer reorder sums and products so that the terms
  /// independent of the parameter set combine into one cached value (the
  /// paper's section 3.4). Not exact: loader and reader then differ from
  /// the original in the last bits (`shaderjit verify` reports by how
  /// much). The original shader ignores it.
  bool Reassociate = false;
  /// Walk strips of pixels around the shader's loops whose control is the
  /// same for every pixel, so that the work inside them vectorizes
  /// (docs/runtime.md). Exact either way; off only to measure the gain.
  bool Strips = true;
  /// The vector width the kernels' loops vectorize at, in bits: 0 for the
  /// widest registers the CPU has (512 with AVX-512, where LLVM would pick
  /// 256), or 128, 256 or 512 to prefer that width (256 to measure against
  /// the default); other values are refused. Exact either way
  /// (docs/runtime.md).
  unsigned VectorBits = 0;
  /// How many vector iterations the kernels' loops interleave: 0 for the
  /// kernel builder's choice (where the pixel work is a long chain of
  /// arithmetic, such as an inlined pow: in the pixel loop 4 in an
  /// original, 4 or 2 in a reader by its length, 2 in a loader; 2 in the
  /// lane loops of strips of originals and readers; LLVM's own elsewhere),
  /// 1 for LLVM's own choice everywhere, or 2 to 8 for that count in every
  /// vectorized loop; other values are refused. Exact either way
  /// (docs/runtime.md, "Interleaving").
  unsigned Interleave = 0;
};

/// Colour planes of a span, float or double per KernelConfig::DoubleOutput.
struct ColourPlanes {
  Plane<double> R, G, B;   ///< DoubleOutput
  Plane<float> Rf, Gf, Bf; ///< float output
  /// The loader run that wrote these planes (Specialization::runLoader);
  /// 0 for planes no loader wrote.
  uint64_t LoaderRun = 0;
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
  /// Shades every pixel of Span into Out (resized to the span). Fails, and
  /// stops early, when a loop in the shader runs past the iteration budget.
  virtual Status run(const PixelSpan &Span, const std::vector<double> &Uniforms,
                     ColourPlanes &Out) const = 0;
  virtual const SpecializeTimings &timings() const = 0;
};

/// The largest per-pixel cache a specialization may allocate: half the
/// machine's physical memory.
size_t maxCacheBytes();

/// The vector width, in bits, that kernels compiled with Config vectorize
/// at on this machine (KernelConfig::VectorBits resolved); 0 where the
/// target keeps its own choice.
unsigned kernelVectorBits(const KernelConfig &Config);

/// Compiles the unspecialized shader with the process's JIT.
Result<std::shared_ptr<const OriginalKernel>>
compileOriginal(const Shader &S, const KernelConfig &Config = {});

/// One cache slot: a structure-of-arrays plane of ElemBytes per pixel.
struct CacheSlotInfo {
  unsigned ElemBytes = 0;
  std::string Type;                ///< "double", "i32", "bool", ...
  std::vector<std::string> Values; ///< the cached values sharing the slot
  /// Per value: the IR instruction, and its shader source line and column
  /// (0 when unknown; library code is attributed to its call in the shader).
  std::vector<std::string> Instructions;
  std::vector<std::pair<unsigned, unsigned>> Locations;
};

/// What a specialization caches, and how it was built.
struct SpecializationInfo {
  std::vector<std::string> Params; ///< the parameter set P
  std::vector<CacheSlotInfo> Slots;
  unsigned BytesPerPixel = 0;
  /// G-buffer bytes per pixel the reader reads (4 per used input among i,
  /// j, depth and the three normal components): with BytesPerPixel and 4
  /// bytes per channel it writes, the reader's memory traffic.
  unsigned ReaderInputBytes = 0;
  /// The colour channels the reader writes (bit 0 red, 1 green, 2 blue):
  /// those that depend on the parameter set. The others keep what the
  /// loader wrote.
  unsigned ReaderChannels = 0b111;
  unsigned readerChannelCount() const {
    return (ReaderChannels & 1) + (ReaderChannels >> 1 & 1) +
           (ReaderChannels >> 2 & 1);
  }
  /// True when splitting failed and the reader is the unspecialized shader
  /// (always correct, never faster); Reason says why.
  bool Unspecialized = false;
  /// True when the split reader would save too little to pay for reading
  /// its cache, so the reader is the unspecialized shader and the loader
  /// only shades the frame with it (never slower than the original); Reason
  /// says by how much.
  bool ReaderIsOriginal = false;
  std::string Reason;
  SpecializeTimings Timings;
  /// Shader source positions (line, column) of computations that depend on
  /// the parameter set: what the paper's Figure 1 underlines.
  std::vector<std::pair<unsigned, unsigned>> DependentMarks;
  /// The loader's and reader's IR before optimization (when requested).
  std::string LoaderIR, ReaderIR;
  /// Every instruction of the shade function with its class (when
  /// requested).
  std::string Classification;
};

/// Per-pixel cache storage: one plane per slot.
struct CacheBuffer {
  size_t Pixels = 0;
  /// The loader run that filled it; 0 before any.
  uint64_t LoaderRun = 0;
  std::vector<Plane<uint8_t>> Planes;
  std::vector<void *> Pointers;
};

/// A cache loader and cache reader for one parameter set. The contract:
///
///   runLoader(Span, U0, Cache, Out)   Out = the colour at U0, whole
///   runReader(Span, U1, Cache, Out)   Out = the colour at U1, in place
///   runReader(Span, U2, Cache, Out)   ...
///
/// where U1, U2, ... differ from U0 only in the parameter set. The loader
/// fills the cache and writes every channel; the reader updates only the
/// channels that depend on the set (info().ReaderChannels) and leaves the
/// others as the loader wrote them, so Out must be the planes of the
/// cache's latest loader run. The reader refuses other planes, a cache
/// no loader filled, and planes of an earlier loader run.
class Specialization {
public:
  virtual ~Specialization() = default;
  virtual const SpecializationInfo &info() const = 0;
  /// Allocates the cache for a span of N pixels; refuses, naming the amount,
  /// when it would need more than maxCacheBytes().
  Result<CacheBuffer> tryAllocateCache(size_t N) const;
  /// As tryAllocateCache; an empty buffer (which the kernels refuse) on
  /// failure.
  CacheBuffer allocateCache(size_t N) const;
  /// Fills Cache for Span with the values independent of the parameter set
  /// and shades Span into Out (resized to the span), every channel. Fails
  /// on a cache not allocated for Span, or past the iteration budget.
  virtual Status runLoader(const PixelSpan &Span,
                           const std::vector<double> &Uniforms,
                           CacheBuffer &Cache, ColourPlanes &Out) const = 0;
  /// Reshades Span from Cache into Out, the planes of the cache's latest
  /// loader run, writing only info().ReaderChannels; only the parameter
  /// set's values may differ from the loader's run.
  virtual Status runReader(const PixelSpan &Span,
                           const std::vector<double> &Uniforms,
                           const CacheBuffer &Cache,
                           ColourPlanes &Out) const = 0;
};

struct SpecializeOptions {
  KernelConfig Kernel;
  /// Keep the loader's and reader's IR in the info (for --emit-llvm).
  bool KeepIR = false;
};

/// Specializes S on the parameter set Params (any non-empty subset of its
/// control parameters) and compiles loader and reader.
Result<std::shared_ptr<const Specialization>>
specialize(const Shader &S, const std::vector<std::string> &Params,
           const SpecializeOptions &Options = {});

struct EngineOptions {
  /// Keep compiled specializations on disk across processes.
  bool DiskCache = true;
  /// The disk cache's folder; empty means $SHADERJIT_CACHE_DIR, else
  /// $XDG_CACHE_HOME/shaderjit, else ~/.cache/shaderjit.
  std::string CacheDir;
};

struct EngineStats {
  unsigned MemoryHits = 0;
  unsigned DiskHits = 0;
  unsigned Compiles = 0;
  /// Disk entries ignored because they were corrupt, truncated or stale.
  unsigned DiskRejects = 0;
};

/// Compiles specializations on demand and caches them in memory and on
/// disk, keyed by (shader IR hash, sorted parameter set, kernel options,
/// LLVM version, CPU and features). Thread-safe: any number of sessions on
/// any threads may share one engine; concurrent requests for the same key
/// compile once.
class Engine {
public:
  explicit Engine(EngineOptions Options = {});
  ~Engine();
  Engine(const Engine &) = delete;
  Engine &operator=(const Engine &) = delete;

  Result<std::shared_ptr<const Specialization>>
  specialize(const Shader &S, const std::vector<std::string> &Params,
             const SpecializeOptions &Options = {});
  Result<std::shared_ptr<const OriginalKernel>>
  original(const Shader &S, const KernelConfig &Config = {});

  EngineStats stats() const;
  /// Where disk entries go (empty when the disk cache is off).
  const std::string &cacheDir() const;
  /// The whole key of a specialization; stored in its disk entry and
  /// compared in full on load.
  static std::string cacheKey(const Shader &S,
                              const std::vector<std::string> &Params,
                              const KernelConfig &Config);
  /// The disk entry's path for a key.
  std::string cachePath(const std::string &Key) const;

private:
  struct Impl;
  std::unique_ptr<Impl> P;
};

/// Scatters a span's colours into an RGB image (three floats per pixel).
void scatterColours(const PixelSpan &Span, const ColourPlanes &C, int Width,
                    std::vector<float> &RGB);

} // namespace shaderjit

#endif // SHADERJIT_ENGINE_H
