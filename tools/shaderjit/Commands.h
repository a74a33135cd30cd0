//===- Commands.h - The shaderjit tool's subcommands ------------*- C++ -*-===//
#ifndef SHADERJIT_TOOL_COMMANDS_H
#define SHADERJIT_TOOL_COMMANDS_H

#include "shaderjit/Diagnostic.h"
#include "shaderjit/Engine.h"
#include "shaderjit/Scene.h"
#include "shaderjit/Shader.h"

#include <string>
#include <vector>

namespace shaderjit {
namespace tool {

/// Prints the diagnostics and returns exit status 1.
int fail(const std::vector<Diagnostic> &Diags);
void printWarnings(const Shader &S);
std::string formatNumber(double V);
/// Splits "a,b,c" (and repeated flags) into names.
std::vector<std::string> splitList(const std::vector<std::string> &Items);
/// The scene at Path, or the built-in default scene for an empty path.
Result<Scene> loadSceneOrDefault(const std::string &Path);
/// Splits text into lines.
std::vector<std::string> sourceLines(const std::string &Source);

int runInfo(const std::string &Path);
int runCheck(const std::vector<std::string> &Paths);

struct RenderOptions {
  std::string ScenePath;
  std::string Output = "out.png";
  std::string GBufferPath;
  int Width = 0, Height = 0;
  std::vector<std::string> Sets;
};
int runRender(const RenderOptions &O);

int runSpecialize(const std::string &Path, const std::vector<std::string> &Raw,
                  bool EmitLLVM, bool Explain, const KernelConfig &Kernel);

struct DemoOptions {
  std::string ScenePath; ///< empty: the default scene
  int Width = 0, Height = 0;
  std::string OutDir = "out";
  int Values = 8;
};
int runDemo(const DemoOptions &O);

struct VerifyOptions {
  std::string ShaderPath, ScenePath;
  std::vector<std::string> Params;
  int Samples = 4;
  int RandomSets = 0;
  bool Fast = false;
  bool Reassociate = false;
  unsigned Seed = 1;
};
int runVerify(const VerifyOptions &O);

/// The least time the rounds of one shader-table row take: where Runs
/// rounds are quicker (small images), rounds go on, up to MaxRoundsPerRun *
/// Runs, so that a pause of the shared machine cannot take the median.
constexpr double MinRowSeconds = 0.2;
constexpr int MaxRoundsPerRun = 10;

struct BenchOptions {
  int Width = 0, Height = 0; ///< 0: the paper's 320x243, then 1920x1080
  int Runs = 11;
  std::string OutDir = "bench/results";
  bool Quick = false;
};
int runBench(const BenchOptions &O);

struct ServeOptions {
  std::string ScenePath;
  std::string Host = "127.0.0.1";
  int Port = 8080;           ///< 0: any free port
  int Width = 0, Height = 0; ///< 0: the scene camera's
  std::string ShadersDir;    ///< shader files the page may open
  int MaxSessions = 4;
  bool Reassociate = false;
};
int runServe(const ServeOptions &O);

} // namespace tool
} // namespace shaderjit

#endif
