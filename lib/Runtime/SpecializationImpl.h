//===- Runtime/SpecializationImpl.h - A JIT-compiled specialization -*- C++
//-*-===//
///
/// \file
/// The Specialization the engine hands out: compiled loader and reader
/// kernels, their cache layout, and the object code they came from (which
/// the disk cache stores).
///
//===----------------------------------------------------------------------===//
#ifndef SHADERJIT_RUNTIME_SPECIALIZATIONIMPL_H
#define SHADERJIT_RUNTIME_SPECIALIZATIONIMPL_H

#include "JIT/JIT.h"
#include "shaderjit/Engine.h"

namespace shaderjit {

/// Symbol names of the kernels in a specialization's object.
constexpr const char *LoaderKernelName = "sj.loader.kernel";
constexpr const char *ReaderKernelName = "sj.reader.kernel";

class JITSpecialization : public Specialization {
public:
  /// Code holds the loader then the reader kernel, or only the reader when
  /// HasLoader is false (an unspecialized fallback, or a reader that is the
  /// original, whose code it may share with the original kernel).
  JITSpecialization(std::shared_ptr<const CompiledModule> Code,
                    SpecializationInfo I, bool Double, bool HasLoader)
      : Code(std::move(Code)), Info(std::move(I)), Double(Double),
        HasLoader(HasLoader) {}

  const SpecializationInfo &info() const override { return Info; }
  Status runLoader(const PixelSpan &Span, const std::vector<double> &Uniforms,
                   CacheBuffer &Cache, ColourPlanes &Out) const override;
  Status runReader(const PixelSpan &Span, const std::vector<double> &Uniforms,
                   const CacheBuffer &Cache, ColourPlanes &Out) const override;

  /// The shader's file name (for diagnostics) and parameter count.
  std::string ShaderName;
  unsigned NumParams = 0;

  const CompiledModule &code() const { return *Code; }
  bool hasLoader() const { return HasLoader; }
  bool doubleOutput() const { return Double; }
  SpecializationInfo &mutableInfo() { return Info; }

private:
  Status checkCache(const PixelSpan &Span, const CacheBuffer &Cache) const;

  std::shared_ptr<const CompiledModule> Code;
  SpecializationInfo Info;
  bool Double;
  bool HasLoader;
};

} // namespace shaderjit

#endif
