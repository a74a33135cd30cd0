//===- Runtime/KernelRun.h - Filling KernelArgs -----------------*- C++ -*-===//
#ifndef SHADERJIT_RUNTIME_KERNELRUN_H
#define SHADERJIT_RUNTIME_KERNELRUN_H

#include "JIT/JIT.h"
#include "JIT/Kernel.h"
#include "shaderjit/Engine.h"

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

/// The error for a kernel stopped by its iteration budget.
Diagnostic budgetExceeded(const std::string &Shader);
/// Checks that a uniform block has room for NumParams parameters.
Status checkUniforms(const std::vector<double> &Uniforms, unsigned NumParams,
                     const std::string &Shader);

} // namespace shaderjit

#endif
