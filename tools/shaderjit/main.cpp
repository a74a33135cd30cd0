//===- main.cpp - The shaderjit command-line tool -------------------------===//
///
/// \file
/// `shaderjit <command>`: info, check, render (and more as the library grows).
/// Every command reports bad input as a diagnostic naming the problem and
/// exits non-zero: 1 for bad input, 2 for a bad command line.
///
//===----------------------------------------------------------------------===//

#include "Commands.h"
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

using namespace shaderjit::tool;

/// An image side in pixels; renderGBuffer refuses images whose whole size
/// is too large, with the memory they would need.
const CLI::Range ImageSide(1, 65536);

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
  Render->add_option(
      "scene", R.ScenePath,
      "Scene file (JSON); the built-in default scene if omitted");
  Render->add_option("-o,--output", R.Output, "Image to write (.png or .exr)")
      ->capture_default_str();
  Render->add_option("--gbuffer", R.GBufferPath,
                     "Also write the G-buffer as OpenEXR");
  Render->add_option("--width", R.Width, "Image width (default: the scene's)")
      ->check(ImageSide);
  Render
      ->add_option("--height", R.Height, "Image height (default: the scene's)")
      ->check(ImageSide);
  Render->add_option("--set", R.Sets, "Set a parameter: OBJECT.PARAM=VALUE");

  std::string SpecPath;
  std::vector<std::string> SpecParams;
  bool EmitLLVM = false, Explain = false;
  KernelConfig SpecKernel;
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
  Spec->add_flag("--fast", SpecKernel.Fast, "Compile in fast mode");
  Spec->add_flag("--reassociate", SpecKernel.Reassociate,
                 "Group the terms independent of the set into one cached "
                 "value (not exact)");

  DemoOptions D;
  auto *Demo = App.add_subcommand(
      "demo", "The paper's experiment on a scene: specialize every "
              "parameter, reshade, verify");
  Demo->add_option("--scene", D.ScenePath,
                   "Scene file, or a shipped scene: default, textured "
                   "(default: the default scene)");
  Demo->add_option("--width", D.Width, "Image width (default 320)")
      ->check(ImageSide);
  Demo->add_option("--height", D.Height, "Image height (default 243)")
      ->check(ImageSide);
  Demo->add_option("--out-dir", D.OutDir, "Where to write the plates")
      ->capture_default_str();
  Demo->add_option("--values", D.Values, "Slider positions per parameter")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();

  VerifyOptions V;
  std::string Mode = "exact";
  auto *Verify = App.add_subcommand(
      "verify", "Check loader+reader against the original shader, bit for bit");
  Verify->add_option("shader", V.ShaderPath, "Shader source file")->required();
  Verify->add_option("scene", V.ScenePath,
                     "Scene whose geometry to use (default: the built-in one)");
  Verify->add_option("-p,--params", V.Params,
                     "One parameter set p[,q...] (default: each parameter)");
  Verify->add_option("--samples", V.Samples, "Value samples per set")
      ->check(CLI::Range(1, 100000))
      ->capture_default_str();
  Verify
      ->add_option("--random-sets", V.RandomSets,
                   "Also check this many random parameter sets")
      ->check(CLI::Range(0, 100000));
  Verify->add_option("--mode", Mode, "exact or fast")
      ->check(CLI::IsMember({"exact", "fast"}))
      ->capture_default_str();
  Verify->add_option("--seed", V.Seed, "Random seed")->capture_default_str();
  Verify->add_flag("--reassociate", V.Reassociate,
                   "Specialize with reassociation and report its error");

  BenchOptions B;
  auto *Bench = App.add_subcommand(
      "bench", "The paper's Table 1 and Figures 7-8: time original, loader "
               "and reader for every parameter of Phong and Texture");
  auto *BenchW = Bench
                     ->add_option("--width", B.Width,
                                  "One image size only (default: 320x243 "
                                  "and 1920x1080)")
                     ->check(ImageSide);
  auto *BenchH =
      Bench->add_option("--height", B.Height, "With --width")->check(ImageSide);
  BenchW->needs(BenchH);
  BenchH->needs(BenchW);
  Bench
      ->add_option("--runs", B.Runs,
                   "Timed runs per kernel (median); the main tables add "
                   "rounds, up to " +
                       std::to_string(MaxRoundsPerRun) +
                       " times as many, where these take under " +
                       std::to_string(int(MinRowSeconds * 1000)) + " ms")
      ->check(CLI::Range(1, 100000))
      ->capture_default_str();
  Bench->add_option("--out", B.OutDir, "Where to write the results")
      ->capture_default_str();
  Bench->add_flag("--quick", B.Quick,
                  "One image size, fewer latency samples (a smoke test)");

  ServeOptions SV;
  auto *Serve = App.add_subcommand(
      "serve", "Serve the interactive viewer (the paper's driver loop) as a "
               "web page; open the printed URL");
  Serve->add_option("scene", SV.ScenePath,
                    "Scene file (JSON); the built-in default scene if omitted");
  Serve->add_option("--port", SV.Port, "Port to listen on (0: any free one)")
      ->check(CLI::Range(0, 65535))
      ->capture_default_str();
  Serve
      ->add_option("--host", SV.Host,
                   "Address to listen on (the loopback unless you say so)")
      ->capture_default_str();
  Serve->add_option("--width", SV.Width, "Image width (default: the scene's)")
      ->check(CLI::Range(1, 4096));
  Serve
      ->add_option("--height", SV.Height, "Image height (default: the scene's)")
      ->check(CLI::Range(1, 4096));
  Serve->add_option("--shaders", SV.ShadersDir,
                    "Folder of shader files the page may open (default: the "
                    "scene's folder)");
  Serve
      ->add_option("--max-sessions", SV.MaxSessions,
                   "Sessions (tabs) kept at once; the least recently used "
                   "goes first")
      ->check(CLI::Range(1, 64))
      ->capture_default_str();
  Serve->add_flag("--reassociate", SV.Reassociate,
                  "Specialize with reassociation (smaller caches, not exact)");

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
    return runSpecialize(SpecPath, SpecParams, EmitLLVM, Explain, SpecKernel);
  if (*Demo)
    return runDemo(D);
  if (*Bench)
    return runBench(B);
  if (*Serve)
    return runServe(SV);
  if (*Verify) {
    V.Fast = Mode == "fast";
    return runVerify(V);
  }
  return 2;
}
