//===- Runtime/KernelRun.h - Filling KernelArgs -----------------*- C++ -*-===//
#ifndef SHADERJIT_RUNTIME_KERNELRUN_H
#define SHADERJIT_RUNTIME_KERNELRUN_H

#include "JIT/JIT.h"
#include "JIT/Kernel.h"
#include "shaderjit/Engine.h"

#include <functional>
#include <memory>

namespace shaderjit {

/// Arguments for a kernel over Span; Out (resized here) may be null for a
/// loader, Cache null for the original shader.
KernelArgs makeKernelArgs(const PixelSpan &Span,
                          const std::vector<double> &Uniforms,
                          const CacheBuffer *Cache, ColourPlanes *Out,
                          bool DoubleOutput);

/// Checks what a KernelConfig may hold (VectorBits 0, 128, 256 or 512;
/// Interleave 0 to 8).
Status checkKernelConfig(const KernelConfig &Config, const std::string &Shader);

/// The kernel builder's options for Config on this JIT's target
/// (KernelConfig::VectorBits 0 resolved to the widest registers).
KernelOptions kernelOptions(const KernelConfig &Config, const JITEngine &JIT);

/// The compiled code of an original kernel from compileOriginal (null for
/// any other OriginalKernel). Its kernel has the reader kernel's symbol name
/// (SpecializationImpl.h), so a specialization whose reader is the original
/// can run, store and reload the same code.
std::shared_ptr<const CompiledModule> originalCode(const OriginalKernel &K);

/// Where specialize gets the original kernel for a specialization whose
/// reader is the original, instead of compiling another copy.
using OriginalSource =
    std::function<Result<std::shared_ptr<const OriginalKernel>>()>;

/// shaderjit::specialize, sharing Original's code (when given) where the
/// reader is the unspecialized shader.
Result<std::shared_ptr<const Specialization>> specializeSharingOriginal(
    const Shader &S, const std::vector<std::string> &Params,
    const SpecializeOptions &Options, const OriginalSource &Original);

/// The error for a kernel stopped by its iteration budget.
Diagnostic budgetExceeded(const std::string &Shader);
/// Checks that a uniform block has room for NumParams parameters.
Status checkUniforms(const std::vector<double> &Uniforms, unsigned NumParams,
                     const std::string &Shader);

} // namespace shaderjit

#endif
