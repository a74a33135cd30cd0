//===- JIT/JIT.h - ORC JIT engine and kernel builder ------------*- C++ -*-===//
///
/// \file
/// One ORC LLJIT per process compiles pixel kernels for the host CPU. JIT'd
/// code links only against an allow-list of host symbols (the math the
/// library needs and what code generation introduces), never the rest of
/// the process.
///
//===----------------------------------------------------------------------===//
#ifndef SHADERJIT_JIT_JIT_H
#define SHADERJIT_JIT_JIT_H

#include "JIT/Kernel.h"

#include "llvm/ADT/StringRef.h"
#include "llvm/Support/Error.h"

#include <memory>
#include <string>
#include <vector>

namespace llvm {
class Function;
class LLVMContext;
class Module;
class TargetMachine;
} // namespace llvm

namespace shaderjit {

/// How floating point is compiled.
enum class MathMode {
  Exact, ///< IEEE as written: no contraction; bit-exact.
  Fast,  ///< FMA contraction allowed; not bit-exact.
};

struct KernelOptions {
  MathMode Mode = MathMode::Exact;
  /// Write doubles instead of floats (the verifier compares unrounded
  /// colours).
  bool DoubleOutput = false;
  /// Walk strips of pixels around the shader's uniform loops so that the
  /// work in them vectorizes (PixelStrips.h).
  bool Strips = true;
  /// The kernel's "prefer-vector-width" in bits; 0 leaves the target's.
  unsigned VectorBits = 0;
  /// Vector iterations interleaved per vectorized loop: 0 for the kernel
  /// builder's choice (chooseInterleave), 1 for LLVM's choice everywhere,
  /// N for N in every pixel and lane loop.
  unsigned Interleave = 0;
};

/// The floating-point operations per pixel from which a vectorized loop
/// interleaves vector iterations (KernelOptions::Interleave 0).
constexpr unsigned HeavyLoopArithmetic = 32;
/// The most floating-point operations per pixel with which a reader's
/// pixel loop interleaves four iterations rather than two.
constexpr unsigned ReaderFourIterationsArithmetic = 64;

/// The kernel builder's interleave count for a vectorized loop of a kernel
/// of kind Kind with Arithmetic floating-point operations per pixel: 1
/// (LLVM's choice) below HeavyLoopArithmetic; otherwise, in a pixel loop,
/// 4 in an original, 4 or 2 in a reader (by
/// ReaderFourIterationsArithmetic) and 2 in a loader, and in a lane loop
/// of a strip 2, or 1 in a loader.
unsigned chooseInterleave(KernelKind Kind, bool LaneLoop, unsigned Arithmetic);

/// Wraps Body, a function with the shade signature (ShadeABI.h) followed,
/// for loaders and readers, by (ptr %Planes, i64 %Index), into a kernel
/// `void Name(ptr %Args, i64 %Begin, i64 %End)` looping over a pixel span.
/// The kernel stores the colour components in Channels (bit K for
/// component K) and leaves the other output planes untouched.
llvm::Function *buildKernel(llvm::Module &M, llvm::Function &Body,
                            llvm::StringRef Name, KernelKind Kind,
                            unsigned NumPlanes, const KernelOptions &Opts,
                            unsigned Channels = AllChannels);

/// Seconds spent compiling one module.
struct CompileTimings {
  double Optimize = 0;
  double Link = 0; ///< Code generation and linking.
};

/// Machine code owned by the JIT; released on destruction.
class CompiledModule {
public:
  ~CompiledModule();
  CompiledModule(const CompiledModule &) = delete;
  CompiledModule &operator=(const CompiledModule &) = delete;

  /// Addresses of the requested symbols, in request order.
  const std::vector<void *> &symbols() const { return Symbols; }
  const CompileTimings &timings() const { return Timings; }
  /// The relocatable object the code was linked from (for the disk cache).
  const std::string &objectCode() const { return Object; }

  struct Impl;
  explicit CompiledModule(std::unique_ptr<Impl> I);

private:
  friend class JITEngine;
  std::unique_ptr<Impl> P;
  std::vector<void *> Symbols;
  CompileTimings Timings;
  std::string Object;
};

/// A texture lookup: (handle, s, t, ds/dx, dt/dx, ds/dy, dt/dy, channel).
using TextureLookupFn = double (*)(double, double, double, double, double,
                                   double, double, int32_t);

/// Installs the function JIT'd code's texture lookups (the allowed symbol
/// shadeabi::TextureLookup) call: the runtime's texture system, which the
/// JIT does not depend on. Until then every lookup reads 0.
void setTextureLookup(TextureLookupFn Fn);

class JITEngine {
public:
  /// The process's engine, created on first use.
  static llvm::Expected<JITEngine &> get();

  /// Optimizes M (O3, host CPU; contraction in fast mode), compiles it to
  /// objects (one per name, in parallel), links them into a JITDylib of its
  /// own and returns the addresses of Names. Thread-safe.
  llvm::Expected<std::unique_ptr<CompiledModule>>
  compile(std::unique_ptr<llvm::Module> M,
          std::unique_ptr<llvm::LLVMContext> Ctx,
          const std::vector<std::string> &Names, MathMode Mode);

  /// Links the objects produced by compile() (CompiledModule::objectCode(),
  /// possibly from another process with the same target) and returns the
  /// addresses of Names.
  llvm::Expected<std::unique_ptr<CompiledModule>>
  loadObject(const std::string &Object, const std::vector<std::string> &Names);

  /// Runs the O3 pipeline the JIT uses, without compiling (for --emit-llvm).
  void optimize(llvm::Module &M, MathMode Mode);

  /// Optimizes M and generates a relocatable object of it.
  llvm::Expected<std::string> emitObject(llvm::Module &M, MathMode Mode,
                                         double &OptimizeSeconds);

  /// Prepares M for this JIT's target (triple, data layout, CPU).
  void configureModule(llvm::Module &M);

  /// The host symbols JIT'd code may call.
  static std::vector<std::string> allowedSymbols();

  /// The host CPU name and features: part of every cache key.
  const std::string &targetDescription() const;

  /// The width of the host's widest vector registers, in bits (512 with
  /// AVX-512F, else 0: the target's own choice).
  unsigned widestVectorBits() const;

  struct Impl;
  explicit JITEngine(std::unique_ptr<Impl> I);
  ~JITEngine();

private:
  std::unique_ptr<Impl> P;
};

} // namespace shaderjit

#endif // SHADERJIT_JIT_JIT_H
