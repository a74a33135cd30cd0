//===- Specialize.cpp - shaderjit specialize ------------------------------===//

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

/// Prints the shader's source with the dependent computations underlined,
/// as the paper's Figure 1 does.
static void printMarkedSource(const Shader &S, const SpecializationInfo &Info) {
  std::vector<std::string> Lines = sourceLines(S.source());
  std::map<unsigned, std::string> Under;
  for (auto [Line, Col] : Info.DependentMarks) {
    if (Line == 0 || Line > Lines.size() || Col == 0)
      continue;
    const std::string &Text = Lines[Line - 1];
    std::string &U = Under[Line];
    U.resize(std::max(U.size(), Text.size()), ' ');
    size_t C = Col - 1, E = C + 1;
    auto Word = [](char Ch) { return isalnum((unsigned char)Ch) || Ch == '_'; };
    if (C < Text.size() && Word(Text[C]))
      while (E < Text.size() && Word(Text[E]))
        ++E;
    for (size_t K = C; K < E && K < U.size(); ++K)
      U[K] = '~';
  }
  for (size_t K = 0; K < Lines.size(); ++K) {
    printf("%4zu | %s\n", K + 1, Lines[K].c_str());
    auto It = Under.find(unsigned(K + 1));
    if (It != Under.end()) {
      std::string U = It->second;
      while (!U.empty() && U.back() == ' ')
        U.pop_back();
      printf("     | %s\n", U.c_str());
    }
  }
}

int runSpecialize(const std::string &Path, const std::vector<std::string> &Raw,
                  bool EmitLLVM, bool Explain, const KernelConfig &Kernel) {
  auto S = Shader::compileFile(Path);
  if (!S)
    return fail(S.diagnostics());
  printWarnings(**S);
  std::vector<std::string> Params = splitList(Raw);
  if (Params.empty())
    return fail({Diagnostic::error("--params", "name at least one parameter")});
  SpecializeOptions Opts;
  Opts.KeepIR = EmitLLVM || Explain;
  Opts.Kernel = Kernel;
  auto Spec = specialize(**S, Params, Opts);
  if (!Spec)
    return fail(Spec.diagnostics());
  const SpecializationInfo &Info = (*Spec)->info();
  std::string Set;
  for (const std::string &P : Info.Params)
    Set += (Set.empty() ? "" : ", ") + P;
  printf("%s specialized on {%s}\n\n", (*S)->name().c_str(), Set.c_str());
  if (Info.ReaderIsOriginal)
    printf("the reader is the unspecialized shader: %s\n\n",
           Info.Reason.c_str());
  if (Info.Unspecialized)
    printf("not split (%s): the reader is the unspecialized shader\n\n",
           Info.Reason.c_str());
  printf("Computations that depend on {%s} are underlined:\n\n", Set.c_str());
  printMarkedSource(**S, Info);
  std::vector<std::string> Lines = sourceLines((*S)->source());
  printf("\nCache: %zu slot%s, %u bytes per pixel\n", Info.Slots.size(),
         Info.Slots.size() == 1 ? "" : "s", Info.BytesPerPixel);
  const char *ChannelNames[] = {"red", "green", "blue"};
  std::string Channels;
  for (unsigned K = 0; K < 3; ++K)
    if (Info.ReaderChannels & (1u << K))
      Channels += (Channels.empty() ? "" : ", ") + std::string(ChannelNames[K]);
  if (Channels.empty())
    Channels = "no channel (none depends on the set)";
  else if (Info.readerChannelCount() < 3)
    Channels += " (the loader writes the rest)";
  printf("Reader writes: %s\n", Channels.c_str());
  for (size_t K = 0; K < Info.Slots.size(); ++K) {
    const CacheSlotInfo &Slot = Info.Slots[K];
    for (size_t V = 0; V < Slot.Values.size(); ++V) {
      auto [Line, Col] = Slot.Locations[V];
      std::string Where =
          Line ? "line " + std::to_string(Line) + ":" + std::to_string(Col)
               : "";
      printf("  slot %zu  %-6s %u B  %-12s %s\n", K, Slot.Type.c_str(),
             Slot.ElemBytes, Where.c_str(), Slot.Instructions[V].c_str());
      if (Line && Line <= Lines.size()) {
        std::string Text = Lines[Line - 1];
        size_t First = Text.find_first_not_of(" \t");
        printf("            %s\n",
               First == std::string::npos ? "" : Text.substr(First).c_str());
      }
    }
  }
  printf("\nSpecialization: analysis and split %.2f ms, optimization %.2f ms, "
         "JIT link %.2f ms\n",
         Info.Timings.Analysis * 1e3, Info.Timings.Optimize * 1e3,
         Info.Timings.Link * 1e3);
  if (Explain)
    printf("\n%s", Info.Classification.c_str());
  if (EmitLLVM)
    printf("\n; cache loader\n%s\n; cache reader\n%s", Info.LoaderIR.c_str(),
           Info.ReaderIR.c_str());
  return 0;
}

} // namespace tool
} // namespace shaderjit
