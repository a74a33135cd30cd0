//===- FrontendFuzzer.cpp - libFuzzer target on the shader front end ------===//
///
/// \file
/// Source text in, a compiled shader or diagnostics out: any input must give
/// one of the two, never a crash, a hang or a sanitizer report. Built with
/// clang and -fsanitize=fuzzer,address,undefined when SHADERJIT_LIBFUZZER is
/// on; seeded from the invalid-shader corpus and the shipped shaders
/// (docs/testing.md).
///
//===----------------------------------------------------------------------===//

#include "shaderjit/Shader.h"

#include <cstdint>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t *Data, size_t Size) {
  std::string Source(reinterpret_cast<const char *>(Data), Size);
  auto S = shaderjit::Shader::compileSource(Source, "fuzz.c");
  if (S) {
    for (const shaderjit::ParamInfo &P : (*S)->params())
      (void)P.Name.size();
  } else {
    for (const shaderjit::Diagnostic &D : S.diagnostics())
      (void)D.str();
  }
  return 0;
}
