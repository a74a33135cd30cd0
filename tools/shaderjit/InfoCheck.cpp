//===- InfoCheck.cpp - shaderjit info and check ---------------------------===//

#include "Commands.h"

#include "shaderjit/Engine.h"
#include "shaderjit/Image.h"
#include "shaderjit/Scene.h"
#include "shaderjit/Session.h"
#include "shaderjit/Shader.h"

#include <chrono>
#include <cstdio>
#include <iostream>
#include <map>
#include <unistd.h>

namespace shaderjit {
namespace tool {

int runInfo(const std::string &Path) {
  auto S = Shader::compileFile(Path);
  if (!S)
    return fail(S.diagnostics());
  printWarnings(**S);
  const Shader &Sh = **S;
  std::cout << "shader " << Sh.name() << " (" << Sh.fileName() << "), "
            << Sh.params().size() << " control parameters\n";
  printf("  %-16s %-7s %-10s %s\n", "name", "type", "default", "range");
  for (const ParamInfo &P : Sh.params()) {
    std::string Range = P.HasRange ? "[" + formatNumber(P.Min) + ", " +
                                         formatNumber(P.Max) + "]"
                                   : "-";
    printf("  %-16s %-7s %-10s %s\n", P.Name.c_str(),
           P.Type == ParamInfo::Kind::Int ? "int" : "double",
           P.HasDefault ? formatNumber(P.Default).c_str() : "-", Range.c_str());
  }
  printf("front end: clang %.1f ms, canonicalization %.1f ms\n",
         Sh.timings().Clang * 1e3, Sh.timings().Canonicalize * 1e3);
  return 0;
}

int runCheck(const std::vector<std::string> &Paths) {
  int Status = 0;
  for (const std::string &Path : Paths) {
    auto S = Shader::compileFile(Path);
    if (!S) {
      std::cerr << formatDiagnostics(S.diagnostics());
      Status = 1;
      continue;
    }
    printWarnings(**S);
    std::cout << Path << ": ok (" << (*S)->name() << ", "
              << (*S)->params().size() << " control parameters)\n";
  }
  return Status;
}

} // namespace tool
} // namespace shaderjit
