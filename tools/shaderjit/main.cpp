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
  return 2;
}
