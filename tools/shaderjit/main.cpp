//===- main.cpp - The shaderjit command-line tool -------------------------===//
///
/// \file
/// `shaderjit <command>`: info, check, render (and more as the library grows).
/// Every command reports bad input as a diagnostic naming the problem and
/// exits non-zero: 1 for bad input, 2 for a bad command line.
///
//===----------------------------------------------------------------------===//

#include "shaderjit/Engine.h"
#include "shaderjit/Image.h"
#include "shaderjit/Scene.h"
#include "shaderjit/Session.h"
#include "shaderjit/Shader.h"

#include <CLI/CLI.hpp>

#include <chrono>
#include <cstdio>
#include <iostream>
#include <map>
#include <unistd.h>

using namespace shaderjit;

namespace {

int fail(const std::vector<Diagnostic> &Diags) {
  std::cerr << formatDiagnostics(Diags);
  return 1;
}

void printWarnings(const Shader &S) {
  if (!S.warnings().empty())
    std::cerr << formatDiagnostics(S.warnings());
}

std::string formatNumber(double V) {
  char Buf[32];
  snprintf(Buf, sizeof(Buf), "%g", V);
  return Buf;
}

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

struct RenderOptions {
  std::string ScenePath;
  std::string Output = "out.png";
  std::string GBufferPath;
  int Width = 0, Height = 0;
  std::vector<std::string> Sets;
};

Result<Scene> loadSceneOrDefault(const std::string &Path) {
  if (Path.empty())
    return defaultScene();
  return loadScene(Path);
}

int runRender(const RenderOptions &O) {
  auto T0 = std::chrono::steady_clock::now();
  auto S = loadSceneOrDefault(O.ScenePath);
  if (!S)
    return fail(S.diagnostics());
  auto Shading = prepareShading(*S, O.Sets);
  if (!Shading)
    return fail(Shading.diagnostics());
  auto G = renderGBuffer(*S, O.Width, O.Height);
  if (!G)
    return fail(G.diagnostics());
  if (!O.GBufferPath.empty()) {
    Status St = writeGBuffer(O.GBufferPath, *G);
    if (!St)
      return fail(St.diagnostics());
  }
  bool Verbose = isatty(STDERR_FILENO) || G->pixelCount() > 1000000;
  auto Img = shadeOriginal(*G, *Shading, {}, [&](size_t K, const std::string &N) {
    if (Verbose)
      std::cerr << "shading object " << K + 1 << "/" << Shading->size() << " '"
                << N << "'\n";
  });
  if (!Img)
    return fail(Img.diagnostics());
  Status St = writeImage(O.Output, *Img);
  if (!St)
    return fail(St.diagnostics());
  double Secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - T0).count();
  std::cout << "wrote " << O.Output << " (" << G->Width << "x" << G->Height
            << ", " << G->Objects.size() << " objects) in "
            << formatNumber(Secs) << " s\n";
  return 0;
}

/// Splits "a,b,c" (and repeated flags) into names.
std::vector<std::string> splitList(const std::vector<std::string> &Items) {
  std::vector<std::string> Out;
  for (const std::string &Item : Items) {
    size_t Start = 0;
    while (Start <= Item.size()) {
      size_t Comma = Item.find(',', Start);
      std::string Name = Item.substr(Start, Comma - Start);
      if (!Name.empty())
        Out.push_back(Name);
      if (Comma == std::string::npos)
        break;
      Start = Comma + 1;
    }
  }
  return Out;
}

std::vector<std::string> sourceLines(const std::string &Source) {
  std::vector<std::string> Lines;
  size_t Start = 0;
  while (Start < Source.size()) {
    size_t End = Source.find('\n', Start);
    if (End == std::string::npos)
      End = Source.size();
    Lines.push_back(Source.substr(Start, End - Start));
    Start = End + 1;
  }
  return Lines;
}

/// Prints the shader's source with the dependent computations underlined,
/// as the paper's Figure 1 does.
void printMarkedSource(const Shader &S, const SpecializationInfo &Info) {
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
                  bool EmitLLVM, bool Explain, bool Fast) {
  auto S = Shader::compileFile(Path);
  if (!S)
    return fail(S.diagnostics());
  printWarnings(**S);
  std::vector<std::string> Params = splitList(Raw);
  if (Params.empty())
    return fail({Diagnostic::error("--params", "name at least one parameter")});
  SpecializeOptions Opts;
  Opts.KeepIR = EmitLLVM || Explain;
  Opts.Kernel.Fast = Fast;
  auto Spec = specialize(**S, Params, Opts);
  if (!Spec)
    return fail(Spec.diagnostics());
  const SpecializationInfo &Info = (*Spec)->info();
  std::string Set;
  for (const std::string &P : Info.Params)
    Set += (Set.empty() ? "" : ", ") + P;
  printf("%s specialized on {%s}\n\n", (*S)->name().c_str(), Set.c_str());
  if (Info.Unspecialized)
    printf("not split (%s): the reader is the unspecialized shader\n\n",
           Info.Reason.c_str());
  printf("Computations that depend on {%s} are underlined:\n\n", Set.c_str());
  printMarkedSource(**S, Info);
  std::vector<std::string> Lines = sourceLines((*S)->source());
  printf("\nCache: %zu slots, %u bytes per pixel\n", Info.Slots.size(),
         Info.BytesPerPixel);
  for (size_t K = 0; K < Info.Slots.size(); ++K) {
    const CacheSlotInfo &Slot = Info.Slots[K];
    for (size_t V = 0; V < Slot.Values.size(); ++V) {
      auto [Line, Col] = Slot.Locations[V];
      std::string Where = Line ? "line " + std::to_string(Line) + ":" +
                                     std::to_string(Col)
                               : "";
      printf("  slot %zu  %-6s %u B  %-12s %s\n", K, Slot.Type.c_str(),
             Slot.ElemBytes, Where.c_str(), Slot.Instructions[V].c_str());
      if (Line && Line <= Lines.size()) {
        std::string Text = Lines[Line - 1];
        size_t First = Text.find_first_not_of(" \t");
        printf("            %s\n", First == std::string::npos
                                        ? ""
                                        : Text.substr(First).c_str());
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

} // namespace

int main(int Argc, char **Argv) {
  CLI::App App{"shaderjit: specializing shaders for interactive shading "
               "(Guenter, Knoblock, Ruf, SIGGRAPH 95)"};
  App.require_subcommand(1);

  std::string InfoPath;
  auto *Info = App.add_subcommand("info", "Show a shader's control parameters");
  Info->add_option("shader", InfoPath, "Shader source file")->required();

  std::vector<std::string> CheckPaths;
  auto *Check = App.add_subcommand(
      "check", "Compile shaders and print diagnostics (exit 1 on errors)");
  Check->add_option("shaders", CheckPaths, "Shader source files")->required();

  RenderOptions R;
  auto *Render = App.add_subcommand(
      "render", "Render a scene through the unspecialized shaders");
  Render->add_option("scene", R.ScenePath,
                     "Scene file (JSON); the built-in default scene if omitted");
  Render->add_option("-o,--output", R.Output, "Image to write (.png or .exr)")
      ->capture_default_str();
  Render->add_option("--gbuffer", R.GBufferPath,
                     "Also write the G-buffer as OpenEXR");
  Render->add_option("--width", R.Width, "Image width (default: the scene's)")
      ->check(CLI::PositiveNumber);
  Render->add_option("--height", R.Height, "Image height (default: the scene's)")
      ->check(CLI::PositiveNumber);
  Render->add_option("--set", R.Sets, "Set a parameter: OBJECT.PARAM=VALUE");

  std::string SpecPath;
  std::vector<std::string> SpecParams;
  bool EmitLLVM = false, Explain = false, Fast = false;
  auto *Spec = App.add_subcommand(
      "specialize",
      "Show what a specialization caches, with the dependent code underlined");
  Spec->add_option("shader", SpecPath, "Shader source file")->required();
  Spec->add_option("-p,--params", SpecParams,
                   "Parameter set: p[,q...] (repeatable)")
      ->required();
  Spec->add_flag("--emit-llvm", EmitLLVM, "Print the loader's and reader's IR");
  Spec->add_flag("--explain", Explain,
                 "Print every instruction's class (static, cache, uniform, "
                 "dynamic)");
  Spec->add_flag("--fast", Fast, "Compile in fast mode");

  try {
    App.parse(Argc, Argv);
  } catch (const CLI::ParseError &E) {
    int Code = App.exit(E);
    return Code == 0 ? 0 : 2;
  }

  if (*Info)
    return runInfo(InfoPath);
  if (*Check)
    return runCheck(CheckPaths);
  if (*Render)
    return runRender(R);
  if (*Spec)
    return runSpecialize(SpecPath, SpecParams, EmitLLVM, Explain, Fast);
  return 2;
}
