//===- Kernels.cpp - Compile and run the unspecialized shader -------------===//
///
/// \file
/// compileOriginal: a private copy of the canonical module, `sj.shade`
/// wrapped by buildKernel into a pixel loop, compiled by the process's JIT
/// under the reader kernel's name (a specialization whose reader is the
/// original shares the code).
///
//===----------------------------------------------------------------------===//

#include "Frontend/Frontend.h"
#include "JIT/JIT.h"
#include "Runtime/KernelRun.h"
#include "Runtime/Parallel.h"
#include "Runtime/SpecializationImpl.h"
#include "Support/ShadeABI.h"
#include "shaderjit/Engine.h"

#include "llvm/IR/LLVMContext.h"
#include "llvm/IR/Module.h"

#include <map>
#include <memory>
#include <mutex>

#include <unistd.h>

using namespace llvm;

namespace shaderjit {

namespace {

class JITOriginalKernel : public OriginalKernel {
public:
  JITOriginalKernel(std::shared_ptr<const CompiledModule> Code, bool Double,
                    SpecializeTimings T, std::string Name)
      : Code(std::move(Code)), Double(Double), Timings(T),
        Name(std::move(Name)) {}

  Status run(const PixelSpan &Span, const std::vector<double> &Uniforms,
             ColourPlanes &Out) const override {
    if (Status St = checkUniforms(Uniforms, NumParams, Name); !St)
      return St;
    KernelArgs A = makeKernelArgs(Span, Uniforms, nullptr, &Out, Double);
    if (!runParallel(reinterpret_cast<KernelFn>(Code->symbols()[0]), A,
                     Span.size()))
      return budgetExceeded(Name);
    return Ok{};
  }

  unsigned NumParams = 0;

  const SpecializeTimings &timings() const override { return Timings; }
  const std::shared_ptr<const CompiledModule> &code() const { return Code; }

private:
  std::shared_ptr<const CompiledModule> Code;
  bool Double;
  SpecializeTimings Timings;
  std::string Name;
};

} // namespace

std::shared_ptr<const CompiledModule> originalCode(const OriginalKernel &K) {
  auto *J = dynamic_cast<const JITOriginalKernel *>(&K);
  return J ? J->code() : nullptr;
}

Diagnostic budgetExceeded(const std::string &Shader) {
  return Diagnostic::error(
      Shader, "a loop ran past the iteration budget (" +
                  std::to_string(IterationBudget) +
                  " iterations per chunk of pixels) and was stopped: does "
                  "a loop in the shader never end?");
}

Status checkUniforms(const std::vector<double> &Uniforms, unsigned NumParams,
                     const std::string &Shader) {
  if (Uniforms.size() != shadeabi::NumGeometryUniforms + NumParams)
    return Diagnostic::error(Shader, "expected " + std::to_string(NumParams) +
                                         " parameter values in the uniform "
                                         "block");
  return Ok{};
}

size_t maxCacheBytes() {
  long Pages = sysconf(_SC_PHYS_PAGES), PageSize = sysconf(_SC_PAGE_SIZE);
  if (Pages <= 0 || PageSize <= 0)
    return size_t(4) << 30;
  return size_t(Pages) * size_t(PageSize) / 2;
}

/// N zeros that stay valid for the process: the surface planes of a span
/// built without them (an imported G-buffer fills them; a test's span may
/// not). One buffer per power-of-two size, never freed.
static const float *zeroPlane(size_t N) {
  static std::mutex Lock;
  static std::map<size_t, std::unique_ptr<float[]>> Planes;
  size_t Size = 1024;
  while (Size < N)
    Size *= 2;
  std::lock_guard<std::mutex> G(Lock);
  std::unique_ptr<float[]> &P = Planes[Size];
  if (!P)
    P = std::make_unique<float[]>(Size); // value-initialized: zeros
  return P.get();
}

KernelArgs makeKernelArgs(const PixelSpan &Span,
                          const std::vector<double> &Uniforms,
                          const CacheBuffer *Cache, ColourPlanes *Out,
                          bool DoubleOutput) {
  KernelArgs A;
  A.I = Span.I.data();
  A.J = Span.J.data();
  A.Depth = Span.Depth.data();
  A.NormalX = Span.NormalX.data();
  A.NormalY = Span.NormalY.data();
  A.NormalZ = Span.NormalZ.data();
  auto Surface = [&](const Plane<float> &P) {
    return P.size() == Span.size() ? P.data() : zeroPlane(Span.size());
  };
  A.S = Surface(Span.S);
  A.T = Surface(Span.T);
  A.DsDx = Surface(Span.DsDx);
  A.DsDy = Surface(Span.DsDy);
  A.DtDx = Surface(Span.DtDx);
  A.DtDy = Surface(Span.DtDy);
  A.Uniforms = Uniforms.data();
  if (Cache)
    A.Planes = Cache->Pointers.data();
  if (Out) {
    Out->resize(Span.size(), DoubleOutput);
    if (DoubleOutput) {
      A.R = Out->R.data();
      A.G = Out->G.data();
      A.B = Out->B.data();
    } else {
      A.R = Out->Rf.data();
      A.G = Out->Gf.data();
      A.B = Out->Bf.data();
    }
  }
  return A;
}

Status checkKernelConfig(const KernelConfig &Config,
                         const std::string &Shader) {
  unsigned V = Config.VectorBits;
  if (V != 0 && V != 128 && V != 256 && V != 512)
    return Diagnostic::error(
        Shader, "KernelConfig::VectorBits is " + std::to_string(V) +
                    "; it must be 0 (the widest vectors the CPU has), 128, "
                    "256 or 512");
  if (Config.Interleave > 8)
    return Diagnostic::error(
        Shader, "KernelConfig::Interleave is " +
                    std::to_string(Config.Interleave) +
                    "; it must be 0 (the kernel builder's choice), 1 "
                    "(LLVM's choice) or a count from 2 to 8");
  return Ok{};
}

KernelOptions kernelOptions(const KernelConfig &Config, const JITEngine &JIT) {
  KernelOptions Opts;
  Opts.Mode = Config.Fast ? MathMode::Fast : MathMode::Exact;
  Opts.DoubleOutput = Config.DoubleOutput;
  Opts.Strips = Config.Strips;
  Opts.VectorBits =
      Config.VectorBits ? Config.VectorBits : JIT.widestVectorBits();
  Opts.Interleave = Config.Interleave;
  return Opts;
}

unsigned kernelVectorBits(const KernelConfig &Config) {
  Expected<JITEngine &> Engine = JITEngine::get();
  if (!Engine) {
    consumeError(Engine.takeError());
    return Config.VectorBits;
  }
  return kernelOptions(Config, *Engine).VectorBits;
}

Result<std::shared_ptr<const OriginalKernel>>
compileOriginal(const Shader &S, const KernelConfig &Config) {
  auto Fail = [&](Error E) {
    return Result<std::shared_ptr<const OriginalKernel>>(
        Diagnostic::error(S.fileName(), toString(std::move(E))));
  };
  if (Status C = checkKernelConfig(Config, S.fileName()); !C)
    return C.diagnostics();
  Expected<JITEngine &> Engine = JITEngine::get();
  if (!Engine)
    return Fail(Engine.takeError());
  auto Ctx = std::make_unique<LLVMContext>();
  Expected<std::unique_ptr<Module>> M = loadShaderModule(S, *Ctx);
  if (!M)
    return Fail(M.takeError());
  Function *Shade = (*M)->getFunction(shadeabi::ShadeFunction);
  KernelOptions Opts = kernelOptions(Config, *Engine);
  buildKernel(**M, *Shade, ReaderKernelName, KernelKind::Original, 0, Opts);
  auto Code = Engine->compile(std::move(*M), std::move(Ctx), {ReaderKernelName},
                              Opts.Mode);
  if (!Code)
    return Fail(Code.takeError());
  SpecializeTimings T;
  T.Optimize = (*Code)->timings().Optimize;
  T.Link = (*Code)->timings().Link;
  auto K = std::make_shared<JITOriginalKernel>(
      std::move(*Code), Config.DoubleOutput, T, S.fileName());
  K->NumParams = unsigned(S.params().size());
  return std::shared_ptr<const OriginalKernel>(K);
}

} // namespace shaderjit
