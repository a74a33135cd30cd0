//===- main.cpp - shaderjit-fuzz: differential testing of the specializer -===//
///
/// \file
/// `shaderjit-fuzz --count N --seed S [--out DIR] [--width W --height H]`
/// generates N random shaders (seeds S, S+1, ...), and for each one tests
/// every single control parameter and a few random parameter sets: the
/// loader run with values V0 then the reader with V1 must give the original
/// shader's colours with V1 bit for bit on every pixel of the default
/// scene's G-buffer (DESIGN.md section 5). A failing case is reduced and
/// written to DIR/failure-SEED.c with the case in a comment header, which
/// `shaderjit-fuzz --replay FILE` runs again. Exit status: 0 when everything
/// passed, 1 on any failure (a front-end rejection of a generated shader is
/// a generator bug and counts as one), 2 for a bad command line.
///
//===----------------------------------------------------------------------===//

#include "Differential.h"
#include "Reducer.h"
#include "ShaderGenerator.h"

#include "shaderjit/Engine.h"
#include "shaderjit/Shader.h"

#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <unistd.h>

using namespace shaderjit;
using namespace shaderjit::fuzz;

namespace {

//===--- Crash reporting ----------------------------------------------------===//

/// What is being tested, for the fatal-signal handler.
volatile uint64_t CurrentSeed = 0;
volatile bool Testing = false;

void onFatalSignal(int Sig) {
  if (Testing) {
    char Buf[128];
    char Digits[24];
    int N = 0;
    uint64_t S = CurrentSeed;
    do {
      Digits[N++] = char('0' + S % 10);
      S /= 10;
    } while (S && N < 23);
    const char *Msg = "\nshaderjit-fuzz: fatal signal while testing seed ";
    size_t L = std::strlen(Msg);
    std::memcpy(Buf, Msg, L);
    while (N)
      Buf[L++] = Digits[--N];
    Buf[L++] = '\n';
    ssize_t Ignored = ::write(2, Buf, L);
    (void)Ignored;
  }
  std::signal(Sig, SIG_DFL);
  std::raise(Sig);
}

//===--- Options and statistics ---------------------------------------------===//

struct Options {
  uint64_t Count = 100;
  uint64_t Seed = 1;
  std::string OutDir = "fuzz-out";
  int Width = 64, Height = 48;
  unsigned Sets = 2;
  unsigned Readers = 2;
  bool Reduce = true;
  double ReduceSeconds = 300;
  unsigned MaxFailures = 0;
  bool Dump = false;
  bool Verbose = false;
  unsigned Progress = 0;
  std::vector<std::string> Replay;
};

struct Stats {
  uint64_t Shaders = 0, Passed = 0, Failed = 0, Rejected = 0;
  uint64_t Sets = 0, Unspecialized = 0, Comparisons = 0;
  uint64_t ShadersWithFallback = 0;
  uint64_t SetsWithCache = 0, CacheBytes = 0, MaxCacheBytes = 0;
  std::map<Verdict, uint64_t> Failures;
  struct Fallback {
    uint64_t Count = 0;
    uint64_t FirstSeed = 0;
    std::string FirstSet;
  };
  std::map<std::string, Fallback> Reasons;
  double FrontendSeconds = 0, OriginalSeconds = 0, SpecializeSeconds = 0,
         RunSeconds = 0;
  double SlowestSeconds = 0;
  uint64_t SlowestSeed = 0;
  std::vector<std::string> FailureLines;
};

std::string joinSet(const std::vector<std::string> &Set) {
  std::string S;
  for (const std::string &P : Set)
    S += (S.empty() ? "" : " ") + P;
  return S;
}

/// Prefixes each line of Text with " * ".
std::string commentLines(const std::string &Text) {
  std::string Out;
  for (const std::string &L : splitLines(Text))
    Out += " * " + L + "\n";
  return Out;
}

std::string readFile(const std::string &Path, bool &Ok) {
  std::ifstream In(Path, std::ios::binary);
  Ok = bool(In);
  std::stringstream SS;
  SS << In.rdbuf();
  return SS.str();
}

bool writeFile(const std::string &Path, const std::string &Text) {
  std::error_code EC;
  std::filesystem::create_directories(
      std::filesystem::path(Path).parent_path(), EC);
  std::ofstream Out(Path, std::ios::binary);
  Out << Text;
  return bool(Out);
}

/// The parameter sets tried on a shader: each parameter alone, then Extra
/// random subsets of two or more.
std::vector<std::vector<std::string>> parameterSets(const Shader &S,
                                                    unsigned Extra,
                                                    Random &R) {
  std::vector<std::vector<std::string>> Sets;
  const std::vector<ParamInfo> &Ps = S.params();
  for (const ParamInfo &P : Ps)
    Sets.push_back({P.Name});
  if (Ps.size() < 2)
    return Sets;
  for (unsigned K = 0; K < Extra; ++K) {
    size_t N = size_t(R.range(2, int64_t(Ps.size())));
    std::vector<size_t> Idx(Ps.size());
    for (size_t I = 0; I < Idx.size(); ++I)
      Idx[I] = I;
    for (size_t I = Idx.size() - 1; I > 0; --I)
      std::swap(Idx[I], Idx[R.below(I + 1)]);
    Idx.resize(N);
    std::sort(Idx.begin(), Idx.end());
    std::vector<std::string> Set;
    for (size_t I : Idx)
      Set.push_back(Ps[I].Name);
    Sets.push_back(Set);
  }
  return Sets;
}

/// Reduces a failing case and writes DIR/failure-SEED.c (and the unreduced
/// shader as failure-SEED.orig.c); returns the path.
std::string reportFailure(const Options &O, const GeneratedShader &G,
                          const Shader &S, const TestCase &C,
                          const CaseResult &First, const Fixture &F) {
  std::vector<std::string> Names;
  for (const ParamInfo &P : S.params())
    Names.push_back(P.Name);
  std::string Reduced = G.Source;
  ReduceStats RS;
  if (O.Reduce && First.V != Verdict::OriginalError) {
    Verdict Want = First.V;
    auto StillFails = [&](const std::string &Src) {
      return runSource(Src, G.Name + ".c", C, F, &Names).V == Want;
    };
    ReduceOptions RO;
    RO.MaxSeconds = O.ReduceSeconds;
    Reduced = reduceSource(G.Source, StillFails, RO, &RS);
  }
  CaseResult Now = runSource(Reduced, G.Name + ".c", C, F, &Names);
  if (Now.V != First.V) { // cannot happen unless the reducer lost it
    Reduced = G.Source;
    Now = First;
  }
  std::string Base = O.OutDir + "/failure-" + std::to_string(G.Seed);
  std::ostringstream H;
  H << "/* shaderjit-fuzz failure, seed " << G.Seed << ": "
    << verdictName(Now.V) << "\n";
  if (O.Reduce)
    H << " * Reduced from " << RS.LinesBefore << " to " << RS.LinesAfter
      << " lines (" << RS.Tests << " tests, " << int(RS.Seconds) << " s);"
      << " the original is " << std::filesystem::path(Base).filename().string()
      << ".orig.c.\n";
  H << " * Parameter set: " << joinSet(C.Set) << "\n";
  H << " * Loader values: " << formatValues(S.params(), C.V0) << "\n";
  for (size_t K = 0; K < C.V1.size(); ++K)
    H << " * Reader values " << K << ": " << formatValues(S.params(), C.V1[K])
      << "\n";
  H << " * Non-set parameters are the same for loader and readers.\n";
  H << commentLines(Now.Message);
  H << " * Replay: shaderjit-fuzz --replay " << Base << ".c\n";
  H << formatCase(C, S.params(), F.G.Width, F.G.Height);
  H << " */\n";
  writeFile(Base + ".c", H.str() + Reduced);
  writeFile(Base + ".orig.c", "/* unreduced; the case is in failure-" +
                                  std::to_string(G.Seed) + ".c */\n" +
                                  G.Source);
  return Base + ".c";
}

//===--- The fuzzing loop ----------------------------------------------------===//

int runFuzz(const Options &O) {
  auto FR = makeFixture(O.Width, O.Height);
  if (!FR) {
    std::cerr << FR.message();
    return 1;
  }
  const Fixture &F = *FR;
  Stats St;
  auto T0 = std::chrono::steady_clock::now();
  auto Elapsed = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() -
                                         T0)
        .count();
  };
  KernelConfig KC;
  KC.DoubleOutput = true;
  for (uint64_t Index = 0; Index < O.Count; ++Index) {
    uint64_t Seed = O.Seed + Index;
    CurrentSeed = Seed;
    Testing = true;
    auto TS = std::chrono::steady_clock::now();
    GeneratedShader G = generateShader(Seed);
    ++St.Shaders;
    bool Failed = false;
    auto Fail = [&](const std::string &Line) {
      Failed = true;
      St.FailureLines.push_back(Line);
      std::cout << "FAIL " << Line << std::endl;
    };
    auto Since = [](std::chrono::steady_clock::time_point T) {
      return std::chrono::duration<double>(std::chrono::steady_clock::now() -
                                           T)
          .count();
    };
    auto S = Shader::compileSource(G.Source, G.Name + ".c");
    St.FrontendSeconds += Since(TS);
    if (!S) {
      ++St.Rejected;
      std::string Path = O.OutDir + "/rejected-" + std::to_string(Seed) + ".c";
      writeFile(Path, G.Source);
      Fail("seed " + std::to_string(Seed) +
           ": generator bug, the front end rejected the shader (" + Path +
           "):\n" + S.message());
    } else if ((*S)->params().size() != G.Params.size()) {
      Fail("seed " + std::to_string(Seed) +
           ": generator bug, the shader has " +
           std::to_string((*S)->params().size()) + " parameters, expected " +
           std::to_string(G.Params.size()));
    } else {
      auto TO = std::chrono::steady_clock::now();
      auto Orig = compileOriginal(**S, KC);
      St.OriginalSeconds += Since(TO);
      if (!Orig) {
        ++St.Failures[Verdict::OriginalError];
        Fail("seed " + std::to_string(Seed) +
             ": compileOriginal failed:\n" + Orig.message());
      } else {
        Random R(Seed * 0x9e3779b97f4a7c15ULL ^ 0x5eedf00dULL);
        bool AnyFallback = false;
        for (const auto &Set : parameterSets(**S, O.Sets, R)) {
          TestCase C = makeCase(**S, Set, O.Readers, R);
          CaseResult Res = runCase(**S, **Orig, C, F);
          ++St.Sets;
          St.Comparisons += Res.Comparisons;
          St.SpecializeSeconds += Res.SpecializeSeconds;
          if (Res.CacheBytes) {
            ++St.SetsWithCache;
            St.CacheBytes += Res.CacheBytes;
            St.MaxCacheBytes = std::max<uint64_t>(St.MaxCacheBytes,
                                                  Res.CacheBytes);
          }
          St.RunSeconds += Res.RunSeconds;
          if (Res.Unspecialized) {
            ++St.Unspecialized;
            AnyFallback = true;
            auto &FB = St.Reasons[Res.Reason];
            if (FB.Count++ == 0) {
              FB.FirstSeed = Seed;
              FB.FirstSet = joinSet(Set);
            }
          }
          if (O.Verbose)
            std::cout << "seed " << Seed << " {" << joinSet(Set)
                      << "}: " << verdictName(Res.V)
                      << (Res.Unspecialized ? " (unspecialized)" : "")
                      << std::endl;
          if (Res.V == Verdict::Pass)
            continue;
          ++St.Failures[Res.V];
          std::cout << "seed " << Seed << " {" << joinSet(Set)
                    << "}: " << verdictName(Res.V) << "\n"
                    << Res.Message << "reducing..." << std::endl;
          std::string Path = reportFailure(O, G, **S, C, Res, F);
          Fail("seed " + std::to_string(Seed) + " {" + joinSet(Set) +
               "}: " + verdictName(Res.V) + ", reduced case in " + Path);
          break;
        }
        St.ShadersWithFallback += AnyFallback;
      }
    }
    Testing = false;
    (Failed ? St.Failed : St.Passed) += 1;
    double Secs = std::chrono::duration<double>(
                      std::chrono::steady_clock::now() - TS)
                      .count();
    if (Secs > St.SlowestSeconds) {
      St.SlowestSeconds = Secs;
      St.SlowestSeed = Seed;
    }
    if (O.Progress && (Index + 1) % O.Progress == 0)
      std::cerr << "[" << Index + 1 << "/" << O.Count << "] " << St.Passed
                << " passed, " << St.Failed << " failed, " << St.Sets
                << " sets, " << St.Comparisons << " pixels, "
                << int(Elapsed()) << " s" << std::endl;
    if (O.MaxFailures && St.Failed >= O.MaxFailures) {
      std::cout << "stopping after " << St.Failed << " failures" << std::endl;
      break;
    }
  }

  std::cout << "shaderjit-fuzz: seeds " << O.Seed << ".."
            << O.Seed + St.Shaders - 1 << ", " << F.G.Width << "x"
            << F.G.Height << " G-buffer (" << F.pixelCount()
            << " object pixels), " << Elapsed() << " s\n";
  std::cout << "  shaders: " << St.Shaders << " (" << St.Rejected
            << " rejected by the front end)\n";
  std::cout << "  parameter sets: " << St.Sets << " (" << St.Unspecialized
            << " unspecialized, in " << St.ShadersWithFallback
            << " shaders)\n";
  std::cout << "  sets with a per-pixel cache: " << St.SetsWithCache
            << " (mean "
            << (St.SetsWithCache ? St.CacheBytes / St.SetsWithCache : 0)
            << " bytes per pixel, max " << St.MaxCacheBytes << ")\n";
  std::cout << "  pixel comparisons: " << St.Comparisons
            << " (three doubles each)\n";
  for (const auto &[V, N] : St.Failures)
    std::cout << "  " << verdictName(V) << ": " << N << "\n";
  std::cout << "  seconds: front end " << St.FrontendSeconds << ", original "
            << St.OriginalSeconds << ", specialize " << St.SpecializeSeconds
            << ", kernels " << St.RunSeconds << "\n";
  std::cout << "  slowest shader: seed " << St.SlowestSeed << ", "
            << St.SlowestSeconds << " s\n";
  if (!St.Reasons.empty()) {
    std::cout << "unspecialized (the splitter fell back), by reason:\n";
    std::vector<std::pair<std::string, Stats::Fallback>> Rs(St.Reasons.begin(),
                                                            St.Reasons.end());
    std::sort(Rs.begin(), Rs.end(), [](const auto &A, const auto &B) {
      return A.second.Count > B.second.Count;
    });
    for (const auto &[Reason, FB] : Rs)
      std::cout << "  " << FB.Count << "x " << Reason << " (first: seed "
                << FB.FirstSeed << " {" << FB.FirstSet << "})\n";
  }
  for (const std::string &L : St.FailureLines)
    std::cout << "failed: " << L.substr(0, L.find('\n')) << "\n";
  std::cout << St.Passed << " passed, " << St.Failed << " failed" << std::endl;
  return St.Failed ? 1 : 0;
}

//===--- Replay ---------------------------------------------------------------===//

int replay(const Options &O) {
  std::vector<std::string> Files;
  for (const std::string &P : O.Replay) {
    std::error_code EC;
    if (std::filesystem::is_directory(P, EC)) {
      std::vector<std::string> In;
      for (const auto &E : std::filesystem::directory_iterator(P))
        if (E.path().extension() == ".c" &&
            E.path().string().find(".orig.c") == std::string::npos)
          In.push_back(E.path().string());
      std::sort(In.begin(), In.end());
      Files.insert(Files.end(), In.begin(), In.end());
    } else {
      Files.push_back(P);
    }
  }
  std::map<std::pair<int, int>, Fixture> Fixtures;
  unsigned Passed = 0, Failed = 0;
  for (const std::string &Path : Files) {
    bool Ok;
    std::string Src = readFile(Path, Ok);
    TestCase C;
    int W, H;
    std::string Err;
    if (!Ok || !parseCase(Src, C, W, H, Err)) {
      std::cout << "FAIL " << Path << ": "
                << (Ok ? Err : std::string("cannot read the file")) << "\n";
      ++Failed;
      continue;
    }
    auto It = Fixtures.find({W, H});
    if (It == Fixtures.end()) {
      auto FR = makeFixture(W, H);
      if (!FR) {
        std::cout << "FAIL " << Path << ": " << FR.message();
        ++Failed;
        continue;
      }
      It = Fixtures.emplace(std::make_pair(W, H), FR.take()).first;
    }
    CaseResult R = runSource(Src, std::filesystem::path(Path).filename(), C,
                             It->second);
    if (R.V == Verdict::Pass) {
      std::cout << "PASS " << Path << " {" << joinSet(C.Set) << "}"
                << (R.Unspecialized ? " (unspecialized: " + R.Reason + ")"
                                    : "")
                << ", " << R.Comparisons << " pixels\n";
      ++Passed;
    } else {
      std::cout << "FAIL " << Path << " {" << joinSet(C.Set)
                << "}: " << verdictName(R.V) << "\n"
                << R.Message;
      ++Failed;
    }
  }
  std::cout << Passed << " passed, " << Failed << " failed" << std::endl;
  return Failed ? 1 : 0;
}

} // namespace

int main(int Argc, char **Argv) {
  CLI::App App{"shaderjit-fuzz: differential testing of the shader "
               "specializer on random shaders"};
  Options O;
  App.add_option("--count", O.Count, "Number of shaders to generate")
      ->capture_default_str();
  App.add_option("--seed", O.Seed,
                 "Seed of the first shader (shader k has seed SEED + k)")
      ->capture_default_str();
  App.add_option("--out", O.OutDir,
                 "Folder for reduced failures (failure-SEED.c)")
      ->capture_default_str();
  App.add_option("--width", O.Width, "G-buffer width")
      ->check(CLI::Range(1, MaxImageSide))
      ->capture_default_str();
  App.add_option("--height", O.Height, "G-buffer height")
      ->check(CLI::Range(1, MaxImageSide))
      ->capture_default_str();
  App.add_option("--sets", O.Sets,
                 "Random parameter sets per shader, besides every single "
                 "parameter")
      ->capture_default_str();
  App.add_option("--readers", O.Readers,
                 "Reader runs (values V1) per loader run")
      ->check(CLI::Range(1, 16))
      ->capture_default_str();
  App.add_flag("!--no-reduce", O.Reduce, "Write failures unreduced");
  App.add_option("--reduce-seconds", O.ReduceSeconds,
                 "Time limit of one reduction")
      ->capture_default_str();
  App.add_option("--max-failures", O.MaxFailures,
                 "Stop after this many failing shaders (0: never)")
      ->capture_default_str();
  App.add_option("--progress", O.Progress,
                 "Print a progress line every this many shaders (0: never)");
  App.add_flag("--dump", O.Dump,
               "Print the generated shaders instead of testing them");
  App.add_flag("-v,--verbose", O.Verbose, "One line per parameter set");
  App.add_option("--replay", O.Replay,
                 "Run saved cases again (files, or folders of .c files) "
                 "instead of fuzzing");
  try {
    App.parse(Argc, Argv);
  } catch (const CLI::ParseError &E) {
    int RC = App.exit(E);
    return RC ? 2 : 0;
  }

  if (O.Dump) {
    for (uint64_t K = 0; K < O.Count; ++K)
      std::cout << generateShader(O.Seed + K).Source << "\n";
    return 0;
  }
  for (int Sig : {SIGSEGV, SIGABRT, SIGBUS, SIGILL, SIGFPE})
    std::signal(Sig, onFatalSignal);
  if (!O.Replay.empty())
    return replay(O);
  return runFuzz(O);
}
