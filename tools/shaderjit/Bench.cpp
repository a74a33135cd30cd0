//===- Bench.cpp - shaderjit bench: the paper's Table 1 and Figures 7-8 ---===//
///
/// \file
/// The benchmark harness of the paper's section 4.1, a client of the public
/// API only. On the default scene's floor (the largest object, as in the
/// paper) it times, for every control parameter of Texture and of Phong (Phong
/// shades the floor's pixels too, with the largest Phong object's values):
///
///  1. Measure the machine's copy bandwidth (memcpy of a 256 MiB buffer, on
///     one thread and on every hardware thread at once; read + write bytes;
///     the buffers on large pages, as the kernels' planes), again after
///     each resolution; the floors use the best median.
///  2. Compile every specialization with a fresh Engine whose disk cache is
///     off (cold compiles), in exact and in fast mode, keeping the phase
///     timings; in exact mode ColdSamples times, each in an engine of its
///     own, reporting the sample of median total; the front end's timings
///     come from Shader::timings().
///  3. For each resolution (the paper's 320x243 and 1920x1080): gather the
///     floor's span; per parameter and mode, run original, loader and reader
///     once (warm-up), check the reader against the original (exact: memcmp
///     of the float colour planes, at the moved and at the loaded value;
///     fast: the max abs error against the exact original), then time the
///     three kernels interleaved for N rounds (more where N rounds take
///     less than MinRowSeconds) and keep median, min and max.
///  4. Specialization latency for one Phong parameter: cold (fresh engine,
///     no disk), warm (second Engine::specialize, from memory), disk (a new
///     engine reading entries a first engine wrote to a temporary folder).
///  5. Write results.json, results.md (Table 1's layout, with the paper's
///     numbers beside ours) and, through bench/plot.py, figure7.png and
///     figure8.png.
///
//===----------------------------------------------------------------------===//

#include "Commands.h"

#include "shaderjit/Check.h"
#include "shaderjit/Engine.h"
#include "shaderjit/GBuffer.h"
#include "shaderjit/Scene.h"
#include "shaderjit/Session.h"
#include "shaderjit/Shader.h"
#include "shaderjit/Timing.h"
#include "shaderjit/Version.h"

#include <nlohmann/json.hpp>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <set>
#include <sstream>
#include <thread>

#ifndef SHADERJIT_BENCH_DIR
#define SHADERJIT_BENCH_DIR "bench"
#endif

namespace shaderjit {
namespace tool {

namespace {

using Json = nlohmann::ordered_json;

struct Stats {
  double Median = 0, Min = 0, Max = 0;
  size_t Runs = 0;
};

Stats summarize(std::vector<double> V) {
  Stats S;
  if (V.empty())
    return S;
  std::sort(V.begin(), V.end());
  size_t N = V.size();
  S.Median = N % 2 ? V[N / 2] : 0.5 * (V[N / 2 - 1] + V[N / 2]);
  S.Min = V.front();
  S.Max = V.back();
  S.Runs = N;
  return S;
}

Json toJson(const Stats &S) {
  return Json{
      {"median", S.Median}, {"min", S.Min}, {"max", S.Max}, {"runs", S.Runs}};
}

/// The paper's Table 1 (Guenter, Knoblock, Ruf, "Specializing Shaders",
/// SIGGRAPH 95, section 4.1): Texture on the floor of Plate 1 at 320x243 on
/// a 90 MHz Pentium; seconds, and the ratio user shader / cache reader.
struct PaperRow {
  const char *Param;
  double User, Loader, Reader, Ratio;
};
constexpr PaperRow PaperTable1[] = {
    {"scale_z", 31.14, 2.24, 30.54, 1.02},
    {"scale_y", 31.15, 2.43, 30.46, 1.02},
    {"scale_x", 31.14, 2.24, 30.22, 1.03},
    {"r2", 31.27, 32.25, 0.70, 44.95},
    {"r1", 30.95, 32.11, 0.72, 42.82},
    {"ambient", 31.15, 31.33, 0.33, 93.03},
    {"kd", 31.15, 31.22, 0.34, 92.69},
    {"ks", 31.15, 31.02, 0.33, 93.26},
    {"specular", 31.11, 30.70, 0.80, 38.80},
    {"blur", 31.15, 31.32, 0.48, 65.45},
    {"amplitude", 31.15, 32.43, 1.50, 20.83},
    {"flt_terms", 44.81, 2.23, 43.08, 1.04},
    {"blue1", 31.15, 31.25, 0.32, 95.87},
    {"blue0", 31.15, 31.47, 0.33, 95.17},
    {"green1", 31.15, 31.06, 0.32, 96.94},
    {"green0", 31.15, 31.03, 0.33, 95.64},
    {"red1", 31.15, 31.07, 0.33, 95.20},
    {"red0", 31.15, 31.24, 0.32, 97.05},
};

const PaperRow *paperRow(const std::string &Param) {
  for (const PaperRow &R : PaperTable1)
    if (Param == R.Param)
      return &R;
  return nullptr;
}

/// The paper's statements about its results (section 4.1-4.2): speedup
/// thresholds and how many parameters reached them.
struct PaperThreshold {
  double Ratio;
  unsigned Count;
};
const std::map<std::string, std::vector<PaperThreshold>> PaperThresholds = {
    {"phong", {{3, 7}, {7, 6}}},       // of 10 parameters
    {"texture", {{25, 14}, {90, 9}}}}; // of 18 parameters
const std::map<std::string, std::pair<double, double>> PaperRange = {
    {"phong", {1.4, 7.4}}, {"texture", {1.0, 97.0}}};

// Targets of the performance model (bench/README.md).
constexpr double FloorTarget = 1.3;        // memory-bound reader / floor
constexpr double SpecularFloorTarget = 3;  // Texture specular / floor
constexpr double LowestRatio = 0.97;       // 1.0 but for noise
constexpr double LoaderTarget = 1.5;       // loader time / original time
constexpr double ColdTargetMs = 50;        // fresh engine, no disk
constexpr double ColdTextureTargetMs = 80; // the same, one Texture parameter
constexpr double WarmTargetMs = 0.1;       // second specialize, from memory
constexpr double DiskTargetMs = 5;         // new engine, from disk

constexpr size_t BandwidthBytes = size_t(256) << 20;

/// One measurement of the copy bandwidth.
struct Bandwidth {
  std::string When;
  Stats OneThreadSeconds, AllThreadsSeconds;
  double OneThreadGBs = 0, AllThreadsGBs = 0;
  /// Reads alone, with plain loads (readStreams), every thread at once.
  Stats ReadSeconds;
  double ReadGBs = 0;
  unsigned Threads = 1;
  size_t Bytes = 0;
};

/// Reads N bytes as four streams at once (the quarters of the buffer), with
/// plain loads: what a kernel's loads attain, without glibc's copy
/// strategies (non-temporal stores, prefetching) that memcpy uses.
__attribute__((target_clones("avx512f", "avx2", "default"))) uint64_t
readStreams(const char *Data, size_t N) {
  size_t Q = N / 32;
  uint64_t A[4] = {0, 0, 0, 0};
  for (size_t I = 0; I < Q; ++I)
    for (size_t K = 0; K < 4; ++K) {
      uint64_t V;
      std::memcpy(&V, Data + 8 * (I + K * Q), 8);
      A[K] ^= V;
    }
  return A[0] ^ A[1] ^ A[2] ^ A[3];
}

/// Copy bandwidth: memcpy of a Bytes-sized buffer into another, counted as
/// 2 x Bytes of traffic (read + write), median of Reps copies after a
/// warm-up; on one thread, and with every hardware thread copying a buffer
/// of its own at once (so each copy has the same size, and glibc picks the
/// same copy strategy for both).
Bandwidth measureBandwidth(std::string When, size_t Bytes, int Reps) {
  Bandwidth B;
  B.When = std::move(When);
  B.Bytes = Bytes;
  B.Threads = std::max(1u, std::thread::hardware_concurrency());
  // Planes, as the kernels' buffers are, so that both get the same pages.
  std::vector<Plane<char>> Src(B.Threads), Dst(B.Threads);
  for (unsigned T = 0; T < B.Threads; ++T) {
    // Fault every page in before timing.
    Src[T].assign(Bytes, 1);
    Dst[T].assign(Bytes, 2);
  }
  std::vector<double> One, All;
  for (int R = 0; R <= Reps; ++R) {
    Stopwatch T0;
    std::memcpy(Dst[0].data(), Src[0].data(), Bytes);
    double S = T0.seconds();
    if (R)
      One.push_back(S);
  }
  for (int R = 0; R <= Reps; ++R) {
    std::vector<std::thread> Pool;
    Stopwatch T0;
    for (unsigned T = 0; T < B.Threads; ++T)
      Pool.emplace_back(
          [&, T] { std::memcpy(Dst[T].data(), Src[T].data(), Bytes); });
    for (std::thread &Th : Pool)
      Th.join();
    double S = T0.seconds();
    if (R)
      All.push_back(S);
  }
  // Reads alone, every thread reading its own source.
  std::vector<double> Read;
  std::vector<uint64_t> Sink(B.Threads);
  for (int R = 0; R <= Reps; ++R) {
    std::vector<std::thread> Pool;
    Stopwatch T0;
    for (unsigned T = 0; T < B.Threads; ++T)
      Pool.emplace_back(
          [&, T] { Sink[T] = readStreams(Src[T].data(), Bytes); });
    for (std::thread &Th : Pool)
      Th.join();
    double S = T0.seconds();
    if (R)
      Read.push_back(S);
  }
  B.ReadSeconds = summarize(Read);
  B.ReadGBs = double(Bytes) * B.Threads / B.ReadSeconds.Median / 1e9;
  B.OneThreadSeconds = summarize(One);
  B.AllThreadsSeconds = summarize(All);
  B.OneThreadGBs = 2.0 * Bytes / B.OneThreadSeconds.Median / 1e9;
  B.AllThreadsGBs = 2.0 * Bytes * B.Threads / B.AllThreadsSeconds.Median / 1e9;
  return B;
}

Json toJson(const Bandwidth &B) {
  return Json{{"when", B.When},
              {"one_thread_s", toJson(B.OneThreadSeconds)},
              {"all_threads_s", toJson(B.AllThreadsSeconds)},
              {"one_thread_gbs", B.OneThreadGBs},
              {"all_threads_gbs", B.AllThreadsGBs},
              {"read_s", toJson(B.ReadSeconds)},
              {"read_gbs", B.ReadGBs}};
}

/// Fills each row's floor: pixels x (cache bytes + G-buffer input bytes +
/// bytes of the channels it writes) at BytesPerSecond, and the reader's
/// median and fastest
/// time over it.
void addFloors(Json &Resolutions, double BytesPerSecond) {
  for (Json &Res : Resolutions)
    for (Json &Sh : Res["shaders"])
      for (Json &R : Sh["rows"])
        for (const char *Mode : {"exact", "fast"}) {
          Json &M = R[Mode];
          double FloorMs = Res["pixels"].get<double>() *
                           (M["bytes_per_pixel"].get<double>() +
                            M["reader_input_bytes"].get<double>() +
                            M["reader_output_bytes"].get<double>()) /
                           BytesPerSecond * 1e3;
          M["floor_ms"] = FloorMs;
          M["reader_over_floor"] =
              M["reader_ms"]["median"].get<double>() / FloorMs;
          // The fastest run: what the kernel attains when the machine
          // lets it.
          M["reader_min_over_floor"] =
              M["reader_ms"]["min"].get<double>() / FloorMs;
        }
}

/// One chunk of a traffic floor: reads [Begin, End) of every read plane
/// and stores [Begin, End) of every output plane (plain stores, each value
/// depending on what was read, so that nothing is elided and no store
/// becomes a memset), 64 pixels of every plane at a time, so that all
/// planes stream at once as they do in a kernel. Compiled for the vector
/// widths the kernels may use, so that it is not slower than they are at
/// moving the same bytes.
__attribute__((target_clones("avx512f", "avx2", "default"))) void
moveTraffic(const uint8_t *const *Reads, const unsigned *ElemBytes,
            size_t NumReads, float *const *Outs, size_t NumOuts, size_t Begin,
            size_t End) {
  uint64_t Acc = 0;
  for (size_t B0 = Begin; B0 < End; B0 += 64) {
    size_t B1 = std::min(End, B0 + 64);
    for (size_t P = 0; P < NumReads; ++P) {
      // Whole words of the block's bytes, the rest bytewise.
      const uint8_t *B = Reads[P] + B0 * ElemBytes[P];
      size_t N = (B1 - B0) * ElemBytes[P], Words = N / 8;
      for (size_t W = 0; W < Words; ++W) {
        uint64_t V;
        std::memcpy(&V, B + 8 * W, 8);
        Acc ^= V;
      }
      for (size_t K = 8 * Words; K < N; ++K)
        Acc ^= B[K];
    }
    float C = float(Acc & 1) + 0.25f;
    for (size_t P = 0; P < NumOuts; ++P)
      for (size_t I = B0; I < B1; ++I)
        Outs[P][I] = Outs[P][I] * 0.5f + C;
  }
}

/// The reader's memory traffic without its arithmetic, as the kernels run
/// it: chunks of 4096 pixels on TBB's pool, each reading the chunk's part
/// of every cache plane and of as many four-byte G-buffer input planes as
/// the reader reads, and storing the channels it writes. Timed beside the
/// reader, it is the floor of that traffic on this machine at that moment.
class TrafficFloor {
public:
  TrafficFloor(const SpecializationInfo &Info, const CacheBuffer &Cache,
               const PixelSpan &Span)
      : Pixels(Span.size()) {
    for (unsigned K = 0; K < Info.Slots.size(); ++K) {
      Reads.push_back(static_cast<const uint8_t *>(Cache.Pointers[K]));
      ElemBytes.push_back(Info.Slots[K].ElemBytes);
    }
    // Every per-pixel input is a four-byte plane (the kernels read zeros
    // for a plane the span leaves empty); the reader reads
    // ReaderInputBytes / 4 of them.
    const Plane<float> *Floats[] = {
        &Span.Depth, &Span.NormalX, &Span.NormalY, &Span.NormalZ, &Span.S,
        &Span.T,     &Span.DsDx,    &Span.DsDy,    &Span.DtDx,    &Span.DtDy};
    std::vector<const void *> Inputs = {Span.I.data(), Span.J.data()};
    for (const Plane<float> *F : Floats) {
      if (F->size() < Pixels && Zeros.empty())
        Zeros.assign(Pixels, 0.0f);
      Inputs.push_back(F->size() < Pixels ? Zeros.data() : F->data());
    }
    for (unsigned K = 0; K < Info.ReaderInputBytes / 4 && K < Inputs.size();
         ++K) {
      Reads.push_back(static_cast<const uint8_t *>(Inputs[K]));
      ElemBytes.push_back(4);
    }
    Planes.resize(Info.readerChannelCount());
    for (Plane<float> &O : Planes) {
      O.assign(Pixels, 0.5f);
      Outs.push_back(O.data());
    }
  }

  void run() {
    tbb::parallel_for(tbb::blocked_range<size_t>(0, Pixels, 4096),
                      [&](const tbb::blocked_range<size_t> &R) {
                        moveTraffic(Reads.data(), ElemBytes.data(),
                                    Reads.size(), Outs.data(), Outs.size(),
                                    R.begin(), R.end());
                      });
  }

  /// Bytes one run moves (reads, and writes once).
  double bytes() const {
    double B = 4.0 * Outs.size() * Pixels;
    for (unsigned E : ElemBytes)
      B += double(E) * Pixels;
    return B;
  }

private:
  size_t Pixels;
  std::vector<const uint8_t *> Reads;
  std::vector<unsigned> ElemBytes;
  std::vector<Plane<float>> Planes;
  std::vector<float *> Outs;
  Plane<float> Zeros;
};

/// The slider position the reader shades at: three quarters along the
/// parameter's range (a quarter of a unit above the value without one),
/// rounded for an int parameter, and never the loaded value.
double movedValue(const ParamInfo &P, double Loaded) {
  double V = P.HasRange ? P.Min + 0.75 * (P.Max - P.Min) : Loaded + 0.25;
  if (P.Type == ParamInfo::Kind::Int)
    V = std::round(V);
  if (V == Loaded)
    V = P.Type == ParamInfo::Kind::Int ? Loaded + 1 : Loaded * 0.5 + 0.125;
  return V;
}

/// One shader under test: the program, the values its parameters take
/// before the slider moves, and where the values came from.
struct BenchShader {
  std::string Name;  ///< "phong", "texture"
  std::string Title; ///< "Phong", "Texture"
  std::string ValuesFrom;
  std::shared_ptr<const Shader> Program;
  std::vector<double> Values;
  /// Indexed by mode (0 exact, 1 fast, 2 exact with reassociation).
  std::shared_ptr<const OriginalKernel> Original[3];
  std::vector<std::shared_ptr<const Specialization>> Specs[3];
  /// Exact, compiled with each variant's configuration, in variants()'
  /// order (no original where the variant is skipped).
  struct VariantKernels {
    std::shared_ptr<const OriginalKernel> Original;
    std::vector<std::shared_ptr<const Specialization>> Specs;
  };
  std::vector<VariantKernels> Variants;
};

/// The vector width the narrow kernels of the vector-width table use.
constexpr unsigned NarrowVectorBits = 256;

/// A kernel configuration the bench compares the default against, kernel
/// by kernel: the measurements behind two of KernelConfig's defaults.
struct Variant {
  std::string Key;     ///< In each shader's results.
  std::string Section; ///< Its section in results.md.
  std::string Intro;   ///< What the section compares.
  std::string Target;  ///< Its same-bits target.
  std::string Default; ///< The default's column.
  std::string Other;   ///< The variant's column.
  KernelConfig Config;
  /// Why the variant is not measured on this machine; empty if it is.
  std::string Skipped;
};

/// BenchShader::Variants' configurations.
std::vector<Variant> variants() {
  std::string Bits = std::to_string(kernelVectorBits(KernelConfig()));
  std::string Narrow = std::to_string(NarrowVectorBits);
  Variant Width;
  Width.Key = "vector_width";
  Width.Section = "Vector width";
  Width.Intro = "The default, " + Bits +
                "-bit vectors (the widest this CPU has), against " + Narrow +
                "-bit vectors (KernelConfig::VectorBits).";
  Width.Target = "Every kernel of the vector-width table: the same bits at "
                 "both widths";
  Width.Default = Bits + "-bit";
  Width.Other = Narrow + "-bit";
  Width.Config.VectorBits = NarrowVectorBits;
  if (kernelVectorBits(KernelConfig()) <= NarrowVectorBits)
    Width.Skipped =
        "the kernels' vectors are not wider than " + Narrow + " bits";
  Variant Interleave;
  Interleave.Key = "interleave";
  Interleave.Section = "Interleaving";
  Interleave.Intro =
      "The default, the kernel builder's interleave counts for loops with a "
      "long chain of arithmetic per pixel (four in the pixel loops of "
      "originals, four or two in those of readers by the body's length, two "
      "in those of loaders and in the lane loops of originals and readers), "
      "against LLVM's own choice everywhere (KernelConfig::Interleave 1). "
      "Kernels with little arithmetic compile the same both ways: their "
      "rows show how much two timings of one kernel differ.";
  Interleave.Target = "Every kernel of the interleaving table: the same bits "
                      "interleaved or not";
  Interleave.Default = "interleaved";
  Interleave.Other = "LLVM's choice";
  Interleave.Config.Interleave = 1;
  return {Width, Interleave};
}

const char *ModeNames[2] = {"exact", "fast"};
/// Exact math with KernelConfig::Reassociate: measured only where it
/// changes the cache.
constexpr int ReassociateMode = 2;
const char *modeKey(int Mode) {
  return Mode == ReassociateMode ? "reassociate" : ModeNames[Mode];
}

/// Whether a timed row runs round Round: the first Runs always, more, up to
/// MaxRoundsPerRun * Runs, while the rounds since Start took under
/// MinRowSeconds.
bool moreRounds(int Round, int Runs, const Stopwatch &Start) {
  return Round < Runs ||
         (Start.seconds() < MinRowSeconds && Round < MaxRoundsPerRun * Runs);
}

/// Cold compiles of each exact specialization, each in an engine of its
/// own; the latency tables report the median.
constexpr int ColdSamples = 3;

/// Times and checks one (shader, parameter, mode) on a span.
Json benchRow(const BenchShader &BS, size_t ParamIndex, int Mode,
              const PixelSpan &Span, const ObjectGeometry &Geometry, int Runs,
              ColourPlanes *ExactOriginal) {
  const ParamInfo &P = BS.Program->params()[ParamIndex];
  const Specialization &Spec = *BS.Specs[Mode][ParamIndex];
  const OriginalKernel &Orig = *BS.Original[Mode];
  const SpecializationInfo &Info = Spec.info();

  std::vector<double> Loaded = BS.Values, Moved = BS.Values;
  Moved[ParamIndex] = movedValue(P, Loaded[ParamIndex]);
  std::vector<double> U0 = makeUniforms(Geometry, Loaded);
  std::vector<double> U1 = makeUniforms(Geometry, Moved);

  // The checks: the loader's frame at the loaded value, the reader's at the
  // moved one and back.
  auto Check =
      checkSpecialization(Spec, Orig, Span, Geometry, Loaded, {Moved, Loaded});
  bool Verified = Check && Check->exact();
  CacheBuffer Cache = Spec.allocateCache(Span.size());
  ColourPlanes OrigOut, ReadOut;
  Orig.run(Span, U1, OrigOut);
  double MaxErr = 0;
  if (Mode == 0)
    *ExactOriginal = OrigOut;

  // Interleaved so that load on the shared machine hits all three alike.
  // The reader follows the original (not the loader) so that it does not
  // find the cache freshly written in the CPU's caches; it updates the
  // loader's colour planes in place, as in a session.
  // The traffic floor takes turns with the reader in coming first after
  // the original.
  TrafficFloor Floor(Info, Cache, Span);
  std::vector<double> TOrig, TLoad, TRead, TFloor;
  Stopwatch Rounds;
  for (int R = 0; moreRounds(R, Runs, Rounds); ++R) {
    Stopwatch T0;
    Spec.runLoader(Span, U0, Cache, ReadOut);
    TLoad.push_back(T0.milliseconds());
    T0.restart();
    Orig.run(Span, U1, OrigOut);
    TOrig.push_back(T0.milliseconds());
    for (int K = 0; K < 2; ++K) {
      T0.restart();
      if ((R + K) % 2 == 0) {
        Spec.runReader(Span, U1, Cache, ReadOut);
        TRead.push_back(T0.milliseconds());
      } else {
        Floor.run();
        TFloor.push_back(T0.milliseconds());
      }
    }
  }
  // The timed runs must have produced the same image.
  PlaneDifference Last = comparePlanes(OrigOut, ReadOut);
  Verified &= Last.exact();
  double MaxUlp = 0;
  if (Mode != 0) {
    PlaneDifference D = comparePlanes(*ExactOriginal, ReadOut);
    MaxErr = D.MaxAbsError;
    MaxUlp = D.MaxUlpError;
  }

  Stats SO = summarize(TOrig), SL = summarize(TLoad), SR = summarize(TRead),
        SF = summarize(TFloor);
  Json J;
  J["original_ms"] = toJson(SO);
  J["loader_ms"] = toJson(SL);
  J["reader_ms"] = toJson(SR);
  J["ratio"] = SR.Median > 0 ? SO.Median / SR.Median : 0.0;
  J["traffic_floor_ms"] = toJson(SF);
  J["traffic_floor_gbs"] = SF.Median > 0 ? Floor.bytes() / SF.Median / 1e6 : 0;
  J["reader_over_traffic_floor"] = SF.Median > 0 ? SR.Median / SF.Median : 0;
  J["loader_over_original"] = SO.Median > 0 ? SL.Median / SO.Median : 0.0;
  J["bytes_per_pixel"] = Info.BytesPerPixel;
  J["reader_input_bytes"] = Info.ReaderInputBytes;
  // Float colour planes: four bytes per channel the reader writes.
  J["reader_output_bytes"] = 4 * Info.readerChannelCount();
  J["reader_channels"] = Info.ReaderChannels;
  J["unspecialized"] = Info.Unspecialized;
  J["reader_is_original"] = Info.ReaderIsOriginal;
  if (Info.Unspecialized || Info.ReaderIsOriginal)
    J["reason"] = Info.Reason;
  J["moved_value"] = Moved[ParamIndex];
  if (Mode == 0)
    J["verified"] = Verified;
  else {
    J["max_abs_error"] = MaxErr;
    J["max_ulp_error"] = MaxUlp;
  }
  return J;
}

/// Times A and B interleaved, in the order A B, B A, ..., so that a drift
/// in the machine's load weighs on both alike.
std::pair<Stats, Stats> timeInterleaved(const std::function<void()> &A,
                                        const std::function<void()> &B,
                                        int Runs) {
  std::vector<double> TA, TB;
  auto Time = [](const std::function<void()> &F, std::vector<double> &T) {
    Stopwatch W;
    F();
    T.push_back(W.milliseconds());
  };
  for (int R = 0; R < Runs; ++R) {
    bool AFirst = R % 2 == 0;
    Time(AFirst ? A : B, AFirst ? TA : TB);
    Time(AFirst ? B : A, AFirst ? TB : TA);
  }
  return {summarize(TA), summarize(TB)};
}

/// The exact original with and without strips around the shader's loops
/// (KernelConfig::Strips), timed interleaved: what the strips gain, and
/// that they change no bit.
Result<Json> benchStrips(Engine &E, const BenchShader &BS,
                         const PixelSpan &Span, const ObjectGeometry &Geometry,
                         int Runs) {
  KernelConfig Off;
  Off.Strips = false;
  auto Plain = E.original(*BS.Program, Off);
  if (!Plain)
    return Plain.diagnostics();
  const OriginalKernel &Strips = *BS.Original[0];
  std::vector<double> U = makeUniforms(Geometry, BS.Values);
  ColourPlanes A, B;
  Strips.run(Span, U, A);
  (*Plain)->run(Span, U, B);
  auto [SA, SB] = timeInterleaved([&] { Strips.run(Span, U, A); },
                                  [&] { (*Plain)->run(Span, U, B); }, Runs);
  return Json{{"strips_ms", toJson(SA)},
              {"no_strips_ms", toJson(SB)},
              {"speedup", SA.Median > 0 ? SB.Median / SA.Median : 0.0},
              {"same_bits", comparePlanes(A, B).exact()}};
}

/// The exact original and every exact reader compiled by default against
/// the same compiled with Va's configuration (Other), timed interleaved:
/// the measurement behind the default, and that the variant changes no
/// bit. Readers that are the original are left out (their row is the
/// first).
Json benchVariant(const BenchShader &BS, const Variant &Va,
                  const BenchShader::VariantKernels &Other,
                  const PixelSpan &Span, const ObjectGeometry &Geometry,
                  int Runs) {
  if (!Va.Skipped.empty())
    return Json{{"skipped", Va.Skipped}};
  Json Rows = Json::array();
  auto Row = [&](const std::string &Kernel, const std::pair<Stats, Stats> &T,
                 bool Same) {
    Rows.push_back(
        Json{{"kernel", Kernel},
             {"default_ms", toJson(T.first)},
             {"variant_ms", toJson(T.second)},
             {"speedup",
              T.first.Median > 0 ? T.second.Median / T.first.Median : 0.0},
             {"same_bits", Same}});
  };
  std::vector<double> U0 = makeUniforms(Geometry, BS.Values);
  ColourPlanes A, B;
  const OriginalKernel &Default = *BS.Original[0], &Varied = *Other.Original;
  Default.run(Span, U0, A);
  Varied.run(Span, U0, B);
  auto T = timeInterleaved([&] { Default.run(Span, U0, A); },
                           [&] { Varied.run(Span, U0, B); }, Runs);
  Row("user shader", T, comparePlanes(A, B).exact());
  for (size_t K = 0; K < BS.Program->params().size(); ++K) {
    const Specialization &SW = *BS.Specs[0][K], &SN = *Other.Specs[K];
    if (SW.info().Unspecialized || SW.info().ReaderIsOriginal)
      continue;
    std::vector<double> Moved = BS.Values;
    Moved[K] = movedValue(BS.Program->params()[K], Moved[K]);
    std::vector<double> U1 = makeUniforms(Geometry, Moved);
    CacheBuffer CW = SW.allocateCache(Span.size()),
                CN = SN.allocateCache(Span.size());
    SW.runLoader(Span, U0, CW, A);
    SN.runLoader(Span, U0, CN, B);
    auto TR = timeInterleaved([&] { SW.runReader(Span, U1, CW, A); },
                              [&] { SN.runReader(Span, U1, CN, B); }, Runs);
    Row("reader, " + BS.Program->params()[K].Name, TR,
        comparePlanes(A, B).exact());
  }
  return Json{{"default", Va.Default},
              {"variant", Va.Other},
              {"rows", std::move(Rows)}};
}

std::string ms(double V);
std::string ratio(double V);

/// One exact-mode row as the run goes.
void printRow(const std::string &Shader, const std::string &Param,
              const Json &Ex) {
  printf("  %-8s %-10s orig %9s  loader %9s  reader %9s  %7sx  %3u B/px  %s\n",
         Shader.c_str(), Param.c_str(),
         ms(Ex["original_ms"]["median"].get<double>()).c_str(),
         ms(Ex["loader_ms"]["median"].get<double>()).c_str(),
         ms(Ex["reader_ms"]["median"].get<double>()).c_str(),
         ratio(Ex["ratio"].get<double>()).c_str(),
         Ex["bytes_per_pixel"].get<unsigned>(),
         Ex["verified"].get<bool>() ? "verified" : "NOT VERIFIED");
  fflush(stdout);
}

/// One variant comparison of one shader, in one line.
void printVariant(const std::string &Shader, const Variant &Va,
                  const Json &VW) {
  if (VW.contains("skipped")) {
    printf("  %-8s %s: %s\n", Shader.c_str(), Va.Key.c_str(),
           VW["skipped"].get<std::string>().c_str());
    return;
  }
  std::vector<double> Readers;
  bool Same = true;
  for (const Json &R : VW["rows"]) {
    Same &= R["same_bits"].get<bool>();
    if (&R != &VW["rows"][0])
      Readers.push_back(R["speedup"].get<double>());
  }
  std::sort(Readers.begin(), Readers.end());
  printf("  %-8s %s against %s: user shader %sx", Shader.c_str(),
         Va.Default.c_str(), Va.Other.c_str(),
         ratio(VW["rows"][0]["speedup"].get<double>()).c_str());
  if (!Readers.empty())
    printf(", readers %s-%sx", ratio(Readers.front()).c_str(),
           ratio(Readers.back()).c_str());
  printf(", %s\n", Same ? "same bits" : "BITS DIFFER");
  fflush(stdout);
}

/// The textured scene: every object, every parameter but its images (those
/// are swapped, not dragged), exact mode, with the share of the original's
/// time its texture lookups take: the original with the scene's images
/// against the original with none bound, where each lookup returns at once.
Result<Json> benchTextured(Engine &E,
                           const std::vector<std::pair<int, int>> &Sizes,
                           int Runs) {
  auto Sc = loadSceneOrDefault("textured");
  if (!Sc)
    return Sc.diagnostics();
  auto Shading = prepareShading(*Sc);
  if (!Shading)
    return Shading.diagnostics();
  KernelConfig Exact;
  std::vector<BenchShader> Shaders;
  for (const ObjectShading &OS : *Shading) {
    BenchShader BS;
    BS.Name = OS.Name;
    BS.Title = OS.Program->name();
    BS.ValuesFrom = OS.Name;
    BS.Program = OS.Program;
    BS.Values = OS.Params;
    auto Orig = E.original(*OS.Program, Exact);
    if (!Orig)
      return Orig.diagnostics();
    BS.Original[0] = *Orig;
    SpecializeOptions SO;
    SO.Kernel = Exact;
    for (const ParamInfo &P : OS.Program->params()) {
      auto Spec = E.specialize(*OS.Program, {P.Name}, SO);
      if (!Spec)
        return Spec.diagnostics();
      BS.Specs[0].push_back(*Spec);
    }
    Shaders.push_back(std::move(BS));
  }

  Json Resolutions = Json::array();
  for (auto [W, H] : Sizes) {
    auto G = renderGBuffer(*Sc, W, H);
    if (!G)
      return G.diagnostics();
    Json Objects = Json::array();
    for (size_t Obj = 0; Obj < Shaders.size(); ++Obj) {
      const BenchShader &BS = Shaders[Obj];
      PixelSpan Span = gatherPixels(*G, uint32_t(Obj + 1));
      const ObjectGeometry &Geometry = G->Objects[Obj];
      std::vector<double> NoImages = BS.Values;
      for (size_t K = 0; K < NoImages.size(); ++K)
        if (BS.Program->params()[K].Type == ParamInfo::Kind::Texture)
          NoImages[K] = 0;
      std::vector<double> U = makeUniforms(Geometry, BS.Values),
                          UNone = makeUniforms(Geometry, NoImages);
      ColourPlanes Out;
      BS.Original[0]->run(Span, U, Out); // warm-up: the tiles are read
      std::vector<double> TWith, TWithout;
      for (int R = 0; R < Runs; ++R) {
        Stopwatch T0;
        BS.Original[0]->run(Span, U, Out);
        TWith.push_back(T0.milliseconds());
        T0.restart();
        BS.Original[0]->run(Span, UNone, Out);
        TWithout.push_back(T0.milliseconds());
      }
      Stats With = summarize(TWith), Without = summarize(TWithout);
      double Share =
          With.Median > 0 ? (With.Median - Without.Median) / With.Median : 0;
      printf("  textured %-6s %dx%d, %zu px: original %s ms, without images "
             "%s ms: lookups %.0f%% of the original\n",
             BS.Name.c_str(), W, H, Span.size(), ms(With.Median).c_str(),
             ms(Without.Median).c_str(), 100 * Share);
      Json Rows = Json::array();
      for (size_t K = 0; K < BS.Program->params().size(); ++K) {
        const ParamInfo &P = BS.Program->params()[K];
        if (P.Type == ParamInfo::Kind::Texture)
          continue;
        ColourPlanes ExactOriginal;
        Json Row;
        Row["param"] = P.Name;
        Row["exact"] = benchRow(BS, K, 0, Span, Geometry, Runs, &ExactOriginal);
        printRow(BS.Name, P.Name, Row["exact"]);
        Rows.push_back(std::move(Row));
      }
      Objects.push_back({{"object", BS.Name},
                         {"shader", BS.Title},
                         {"pixels", Span.size()},
                         {"original_ms", toJson(With)},
                         {"no_images_original_ms", toJson(Without)},
                         {"lookup_share", Share},
                         {"rows", std::move(Rows)}});
    }
    Resolutions.push_back(
        {{"width", W}, {"height", H}, {"objects", std::move(Objects)}});
  }
  return Json{{"scene", "textured"}, {"resolutions", std::move(Resolutions)}};
}

/// The full-screen case: one Phong object covering every pixel (a plane
/// seen from straight above), so that the original's and the readers' times
/// are those of a whole frame.
std::string fullScreenScene(int W, int H) {
  return R"({"camera": {"eye": [0, 4, 0], "look_at": [0, 0, 0],
                        "up": [0, 0, -1], "fov_y": 40, "width": )" +
         std::to_string(W) + ", \"height\": " + std::to_string(H) +
         R"(},
   "objects": [{"name": "wall", "shape": "plane", "shader": "phong",
                "transform": {"scale": 60}}]})";
}

/// A library routine timed alone: a shader that calls it once per pixel on
/// an argument made from the pixel's world position p and a slider s.
struct Routine {
  const char *Name;
  double S;         ///< the slider's value
  const char *Expr; ///< the one call
};
const Routine Routines[] = {
    {"none", 1.0, "p.x * s"},
    {"noise", 0.5, "noise(VecScalarMul(p, s))"},
    {"pow", 20.0, "pow(fabs(p.x) * 0.01 + 0.05, s)"},
    {"exp", 0.1, "exp(p.x * s)"},
    {"log", 1.0, "log(fabs(p.x) * s)"},
    {"sin", 1.0, "sin(p.x * s)"},
    {"cos", 1.0, "cos(p.x * s)"},
    {"tan", 1.0, "tan(p.x * s)"},
    {"asin", 1.0 / 60, "asin(p.x * s)"},
    {"acos", 1.0 / 60, "acos(p.x * s)"},
    {"atan", 1.0, "atan(p.x * s)"},
    {"atan2", 1.0, "atan2(p.x * s, p.z)"},
};

std::string routineSource(const Routine &R) {
  return std::string("void Routine(int i, int j, Vec eye_position, "
                     "Vec surface_normal, Flt depth, Matrix view_inverse, "
                     "Matrix model_inverse, Matrix shade_inverse, "
                     "PImageStruct dib, double s) {\n"
                     "  Vec p = trans_vector(view_inverse, vec(i, j, depth));\n"
                     "  double r = ") +
         R.Expr + ";\n  SetPixelColor(i, j, vec(r, r, r), dib);\n}\n";
}

/// Times each routine's shader, exact and fast, on Span: milliseconds, and
/// nanoseconds per call per hardware thread beyond the `none` shader.
Result<Json> benchRoutines(Engine &E, const PixelSpan &Span,
                           const ObjectGeometry &Geometry, int Runs) {
  unsigned Threads = std::max(1u, std::thread::hardware_concurrency());
  Json Rows = Json::array();
  double NoneMs[2] = {0, 0};
  for (const Routine &R : Routines) {
    auto S = Shader::compileSource(routineSource(R),
                                   std::string("routine-") + R.Name + ".c");
    if (!S)
      return S.diagnostics();
    std::vector<double> U = makeUniforms(Geometry, {R.S});
    Json Row;
    Row["routine"] = R.Name;
    Row["call"] = R.Expr;
    Row["s"] = R.S;
    // Exact and fast take turns, as the shader tables' kernels do, with as
    // many rounds: a kernel of a millisecond or two (the baseline `none`)
    // otherwise rests on a few samples of a noisy machine.
    std::shared_ptr<const OriginalKernel> Kernels[2];
    ColourPlanes Out[2];
    std::vector<double> T[2];
    for (int Mode = 0; Mode < 2; ++Mode) {
      KernelConfig Config;
      Config.Fast = Mode == 1;
      auto K = E.original(**S, Config);
      if (!K)
        return K.diagnostics();
      Kernels[Mode] = *K;
      Kernels[Mode]->run(Span, U, Out[Mode]);
    }
    Stopwatch Rounds;
    for (int Round = 0; moreRounds(Round, Runs, Rounds); ++Round)
      for (int K = 0; K < 2; ++K) {
        int Mode = (Round + K) % 2;
        Stopwatch T0;
        Kernels[Mode]->run(Span, U, Out[Mode]);
        T[Mode].push_back(T0.milliseconds());
      }
    for (int Mode = 0; Mode < 2; ++Mode) {
      Stats St = summarize(T[Mode]);
      if (R.Name == std::string("none"))
        NoneMs[Mode] = St.Median;
      Json &M = Row[ModeNames[Mode]];
      M["ms"] = toJson(St);
      M["ns_per_call"] = Span.size() ? (St.Median - NoneMs[Mode]) * 1e6 *
                                           Threads / double(Span.size())
                                     : 0.0;
    }
    Rows.push_back(std::move(Row));
  }
  return Json{{"pixels", Span.size()}, {"threads", Threads}, {"rows", Rows}};
}

std::string cpuModel() {
  std::ifstream In("/proc/cpuinfo");
  std::string Line;
  while (std::getline(In, Line))
    if (Line.rfind("model name", 0) == 0) {
      size_t Colon = Line.find(':');
      if (Colon != std::string::npos)
        return Line.substr(Line.find_first_not_of(" \t", Colon + 1));
    }
  return "unknown";
}

std::string loadAverage() {
  std::ifstream In("/proc/loadavg");
  double A = 0, B = 0, C = 0;
  In >> A >> B >> C;
  char Buf[64];
  snprintf(Buf, sizeof(Buf), "%.2f %.2f %.2f", A, B, C);
  return Buf;
}

std::string fmt(const char *Format, double V) {
  char Buf[64];
  snprintf(Buf, sizeof(Buf), Format, V);
  return Buf;
}

/// Milliseconds with three significant figures or more.
std::string ms(double V) {
  if (V >= 100)
    return fmt("%.0f", V);
  if (V >= 10)
    return fmt("%.1f", V);
  if (V >= 1)
    return fmt("%.2f", V);
  return fmt("%.3g", V);
}

std::string msStats(const Json &S) {
  return ms(S["median"].get<double>()) + " (" + ms(S["min"].get<double>()) +
         "–" + ms(S["max"].get<double>()) + ")";
}

std::string ratio(double V) {
  return V >= 10 ? fmt("%.1f", V) : fmt("%.2f", V);
}

/// A target's entry in results.json and results.md.
Json target(std::string Name, std::string Goal, double Measured,
            std::string Shown, bool Met) {
  return Json{{"name", std::move(Name)},
              {"goal", std::move(Goal)},
              {"measured", Measured},
              {"shown", std::move(Shown)},
              {"met", Met}};
}

/// Counts parameters at or above a ratio in one shader's rows.
unsigned countAtLeast(const Json &Rows, const char *Mode, double Threshold) {
  unsigned N = 0;
  for (const Json &R : Rows)
    N += R[Mode]["ratio"].get<double>() >= Threshold;
  return N;
}

std::pair<double, double> ratioRange(const Json &Rows, const char *Mode) {
  double Lo = std::numeric_limits<double>::infinity(), Hi = 0;
  for (const Json &R : Rows) {
    double V = R[Mode]["ratio"].get<double>();
    Lo = std::min(Lo, V);
    Hi = std::max(Hi, V);
  }
  return {Lo, Hi};
}

/// Is the reader the original shader's code (splitting failed, or it saved
/// too little)?
bool readerIsOriginal(const Json &ModeRow) {
  return ModeRow["unspecialized"].get<bool>() ||
         ModeRow["reader_is_original"].get<bool>();
}

/// Evaluates the targets against the measured results.
/// Readers that do little but move their bytes: the floor is their target.
bool isMemoryBound(const std::string &Shader, const std::string &Param) {
  static const std::set<std::string> Phong = {"red", "green", "blue",
                                              "ks",  "kd",    "ambient"};
  static const std::set<std::string> Texture = {
      "red0", "green0", "blue0", "red1", "green1", "blue1",    "ambient",
      "kd",   "ks",     "r1",    "r2",   "blur",   "amplitude"};
  return (Shader == "phong" ? Phong : Texture).count(Param) != 0;
}

Json evaluateTargets(const Json &Results) {
  Json T = Json::array();
  const Json &Resolutions = Results["resolutions"];
  // The thresholds of the paper, at every resolution (exact mode).
  for (const Json &Res : Resolutions) {
    std::string Size = std::to_string(Res["width"].get<int>()) + "x" +
                       std::to_string(Res["height"].get<int>());
    for (const Json &Sh : Res["shaders"]) {
      std::string Name = Sh["shader"];
      unsigned Total = unsigned(Sh["rows"].size());
      for (const PaperThreshold &PT : PaperThresholds.at(Name)) {
        unsigned N = countAtLeast(Sh["rows"], "exact", PT.Ratio);
        T.push_back(
            target(Sh["title"].get<std::string>() +
                       " parameters >= " + fmt("%g", PT.Ratio) + "x at " + Size,
                   ">= " + std::to_string(PT.Count) + " of " +
                       std::to_string(Total) + " (the paper)",
                   N, std::to_string(N) + " of " + std::to_string(Total),
                   N >= PT.Count));
      }
    }
  }
  // No ratio below 1, beyond noise.
  for (int Mode = 0; Mode < 2; ++Mode) {
    unsigned Below = 0, BelowUnspecialized = 0;
    double Lowest = std::numeric_limits<double>::infinity();
    std::string Where;
    for (const Json &Res : Resolutions)
      for (const Json &Sh : Res["shaders"])
        for (const Json &R : Sh["rows"]) {
          double V = R[ModeNames[Mode]]["ratio"].get<double>();
          if (V < Lowest) {
            Lowest = V;
            Where = Sh["title"].get<std::string>() + " " +
                    R["param"].get<std::string>() + " at " +
                    std::to_string(Res["width"].get<int>()) + "x" +
                    std::to_string(Res["height"].get<int>());
          }
          Below += V < LowestRatio;
          // A reader that is the original's code differs from it by noise.
          BelowUnspecialized +=
              V < LowestRatio && readerIsOriginal(R[ModeNames[Mode]]);
        }
    T.push_back(target(std::string("ratios below ") + fmt("%g", LowestRatio) +
                           " (" + ModeNames[Mode] + " mode, every resolution)",
                       "none", Below,
                       std::to_string(Below) + " (lowest " +
                           fmt("%.3f", Lowest) + "x: " + Where + "; " +
                           std::to_string(BelowUnspecialized) +
                           " of them with the original as the reader)",
                       Below == 0));
  }
  // Reader / floor for the memory-bound readers, and loader / original,
  // at the largest resolution, per parameter (exact mode).
  const Json &Largest = Resolutions.back();
  std::string Size = std::to_string(Largest["width"].get<int>()) + "x" +
                     std::to_string(Largest["height"].get<int>());
  for (const Json &Sh : Largest["shaders"])
    for (const Json &R : Sh["rows"]) {
      std::string Param = R["param"];
      double Goal = isMemoryBound(Sh["shader"], Param) ? FloorTarget
                    : Sh["shader"] == "texture" && Param == "specular"
                        ? SpecularFloorTarget
                        : 0;
      if (!Goal)
        continue;
      double F = R["exact"]["reader_over_floor"].get<double>();
      T.push_back(target(Sh["title"].get<std::string>() + " " + Param +
                             ": reader / memory floor at " + Size,
                         "<= " + fmt("%g", Goal) + "x", F, ratio(F) + "x",
                         F <= Goal));
    }
  for (const Json &Sh : Largest["shaders"])
    for (const Json &R : Sh["rows"]) {
      double L = R["exact"]["loader_over_original"].get<double>();
      T.push_back(target(Sh["title"].get<std::string>() + " " +
                             R["param"].get<std::string>() +
                             ": loader / original at " + Size,
                         "<= " + fmt("%g", LoaderTarget) + "x", L,
                         ratio(L) + "x", L <= LoaderTarget));
    }
  const Json &Lat = Results["latency"];
  auto Latency = [&](const char *Key, const char *What, double Goal) {
    double V = Lat[Key]["median"].get<double>();
    T.push_back(target(std::string("specialization latency, ") + What + " (" +
                           Lat["shader"].get<std::string>() + " " +
                           Lat["param"].get<std::string>() + ")",
                       "<= " + fmt("%g", Goal) + " ms", V, ms(V) + " ms",
                       V <= Goal));
  };
  // Exact math at vector speed: Phong's pow-bound parameters, the full
  // screen, noise.
  for (const Json &Res : Resolutions) {
    std::string Size = std::to_string(Res["width"].get<int>()) + "x" +
                       std::to_string(Res["height"].get<int>());
    for (const Json &Sh : Res["shaders"]) {
      if (Sh["shader"] != "phong")
        continue;
      for (const Json &R : Sh["rows"]) {
        std::string Param = R["param"];
        double Goal = Param == "specular"                               ? 4.0
                      : Param == "lx" || Param == "ly" || Param == "lz" ? 1.5
                                                                        : 0.0;
        if (Goal == 0)
          continue;
        double V = R["exact"]["ratio"].get<double>();
        T.push_back(target("Phong " + Param + " ratio at " + Size + " (exact)",
                           ">= " + fmt("%g", Goal) + "x", V, ratio(V) + "x",
                           V >= Goal));
      }
    }
  }
  // The strips: Texture's original against the same build without them,
  // at the largest size; every shader's bits unchanged.
  for (const Json &Sh : Largest["shaders"]) {
    const Json &St = Sh["strips"];
    if (Sh["shader"] == "texture") {
      double V = St["speedup"].get<double>();
      T.push_back(target("Texture exact original at " + Size +
                             ": with strips against without",
                         ">= 2.5x faster", V, ratio(V) + "x", V >= 2.5));
    }
    bool Same = St["same_bits"].get<bool>();
    T.push_back(target(Sh["title"].get<std::string>() + " original at " + Size +
                           ": the same bits with and without strips",
                       "same bits", Same ? 1 : 0, Same ? "same" : "differ",
                       Same));
  }
  // Neither variant changes a bit, at any size.
  for (const Variant &Va : variants()) {
    unsigned Kernels = 0, Differ = 0;
    for (const Json &Res : Results["resolutions"])
      for (const Json &Sh : Res["shaders"])
        for (const Json &R : Sh[Va.Key].value("rows", Json::array())) {
          ++Kernels;
          Differ += !R["same_bits"].get<bool>();
        }
    if (Kernels)
      T.push_back(target(Va.Target, "same bits", Differ,
                         std::to_string(Kernels - Differ) + " of " +
                             std::to_string(Kernels) + " the same",
                         Differ == 0));
  }

  const Json &FS = Results["fullscreen"];
  std::string FSize = std::to_string(FS["width"].get<int>()) + "x" +
                      std::to_string(FS["height"].get<int>());
  for (const Json &R : FS["rows"]) {
    if (R["param"] != "specular")
      continue;
    double Exact = R["exact"]["original_ms"]["median"].get<double>();
    double Fast = R["fast"]["original_ms"]["median"].get<double>();
    double Over = Fast > 0 ? Exact / Fast : 0;
    T.push_back(target("full screen " + FSize +
                           ": exact original / fast original (Phong)",
                       "<= 1.25x", Over, ratio(Over) + "x", Over <= 1.25));
    double V = R["exact"]["ratio"].get<double>();
    T.push_back(
        target("full screen " + FSize + ": exact specular reader speedup",
               ">= 4x", V, ratio(V) + "x", V >= 4.0));
  }
  for (const Json &R : FS["routines"]["rows"])
    if (R["routine"] == "noise") {
      double V = R["exact"]["ns_per_call"].get<double>();
      T.push_back(target("noise: ns per call per core at " + FSize + " (exact)",
                         "<= 16 ns", V, fmt("%.1f", V) + " ns", V <= 16.0));
    }
  Latency("cold_ms", "cold", ColdTargetMs);
  // Every parameter's cold compile (the specialization block: the median of
  // ColdSamples engines, no disk), exact mode.
  for (const Json &Sp : Results["specialization"]) {
    double Goal =
        Sp["shader"] == "texture" ? ColdTextureTargetMs : ColdTargetMs;
    std::vector<double> V;
    for (const Json &R : Sp["params"])
      V.push_back(R["exact"]["total_ms"].get<double>());
    Stats S = summarize(V);
    unsigned Within =
        std::count_if(V.begin(), V.end(), [&](double X) { return X <= Goal; });
    T.push_back(target("cold specialization, each " +
                           Sp["title"].get<std::string>() + " parameter",
                       "<= " + fmt("%g", Goal) + " ms", S.Max,
                       std::to_string(Within) + " of " +
                           std::to_string(V.size()) + " (median " +
                           ms(S.Median) + ", max " + ms(S.Max) + " ms)",
                       Within == V.size()));
  }
  Latency("warm_memory_ms", "warm from memory", WarmTargetMs);
  Latency("disk_ms", "from disk", DiskTargetMs);
  return T;
}

/// results.md: Table 1's layout per shader and resolution, the latency
/// tables and the targets.
std::string markdown(const Json &Results) {
  std::ostringstream O;
  const Json &M = Results["machine"];
  O << "# shaderjit bench results\n\n"
    << "`" << Results["command"].get<std::string>() << "` on "
    << M["cpu"].get<std::string>() << " (" << M["cores"].get<unsigned>()
    << " hardware threads, a shared machine; load average "
    << M["load_average_start"].get<std::string>() << " at the start, "
    << M["load_average_end"].get<std::string>() << " at the end), shaderjit "
    << Results["version"].get<std::string>() << ". Times in milliseconds: "
    << "median (min–max) of " << Results["runs"].get<int>()
    << " runs after a warm-up, or more in the shader tables where those "
       "took under "
    << fmt("%.1f", MinRowSeconds) << " s (up to " << MaxRoundsPerRun
    << " times as many; `runs` of each row in results.json); the ratio is "
       "user shader / cache reader (medians of the same run).\n\n";
  const Json &BW = Results["bandwidth"];
  O << "Copy bandwidth (memcpy of a 256 MiB buffer, on large pages as the "
       "kernels' planes are, 2 x 256 MiB read + write bytes per copy, median "
       "of "
    << BW["batches"][0]["one_thread_s"]["runs"].get<size_t>()
    << " copies; GB/s on one thread / on " << BW["threads"].get<unsigned>()
    << " threads each copying its own buffer):";
  for (const Json &B : BW["batches"])
    O << " " << B["when"].get<std::string>() << " "
      << fmt("%.1f", B["one_thread_gbs"].get<double>()) << " / "
      << fmt("%.1f", B["all_threads_gbs"].get<double>()) << ";";
  O << " the reader's floor is pixels x (cache bytes + G-buffer input bytes "
       "+ 4 bytes per colour channel it writes) / the best of these, "
    << fmt("%.1f", BW["floor_gbs"].get<double>())
    << " GB/s. Reads alone with plain loads (the source buffer read as four "
       "streams, on every thread at once), GB/s:";
  for (const Json &B : BW["batches"])
    O << " " << B["when"].get<std::string>() << " "
      << fmt("%.1f", B["read_gbs"].get<double>()) << ";";
  O << " memcpy attains more through its own strategies for large copies "
       "(non-temporal stores, prefetching), which a kernel's plain loads and "
       "stores do not have. The traffic floor is those bytes moved without "
       "the reader's "
       "arithmetic (the same planes read, the same channels stored, in the "
       "kernels' chunks on the same threads), timed beside the reader in "
       "the same rounds: the reader's time over its median, and the rate it "
       "moved them at.\n\n";

  for (const Json &Res : Results["resolutions"]) {
    for (const Json &Sh : Res["shaders"]) {
      std::string Name = Sh["shader"];
      bool IsTexture = Name == "texture";
      O << "## " << Sh["title"].get<std::string>() << ", "
        << Res["width"].get<int>() << "x" << Res["height"].get<int>() << " ("
        << Res["pixels"].get<size_t>() << " pixels of the floor)\n\n"
        << Sh["note"].get<std::string>() << "\n\n";
      O << "| Parameter | User Shader | Cache Loader | Cache Reader | Ratio |"
        << (IsTexture ? " Paper ratio |" : "")
        << " B/px | Reader / floor (min) | Reader / traffic floor (GB/s) | "
           "Loader / user | Verified | Fast reader | Fast ratio | Fast max "
           "error | Reassociated |\n"
        << "| --- | ---: | ---: | ---: | ---: |" << (IsTexture ? " ---: |" : "")
        << " ---: | ---: | ---: | ---: | :---: | ---: | ---: | ---: | ---: "
           "|\n";
      for (const Json &R : Sh["rows"]) {
        const Json &E = R["exact"], &F = R["fast"];
        O << "| " << R["param"].get<std::string>() << " | "
          << msStats(E["original_ms"]) << " | " << msStats(E["loader_ms"])
          << " | " << msStats(E["reader_ms"]) << " | "
          << ratio(E["ratio"].get<double>()) << " |";
        if (IsTexture)
          O << " " << ratio(R["paper_ratio"].get<double>()) << " |";
        O << " " << E["bytes_per_pixel"].get<unsigned>()
          << (readerIsOriginal(E) ? " (reader = original)" : "") << " | "
          << ratio(E["reader_over_floor"].get<double>()) << " ("
          << ratio(E["reader_min_over_floor"].get<double>()) << ") | "
          << ratio(E["reader_over_traffic_floor"].get<double>()) << " ("
          << fmt("%.1f", E["traffic_floor_gbs"].get<double>()) << ") | "
          << ratio(E["loader_over_original"].get<double>()) << " | "
          << (E["verified"].get<bool>() ? "yes" : "**NO**") << " | "
          << ms(F["reader_ms"]["median"].get<double>()) << " | "
          << ratio(F["ratio"].get<double>()) << " | "
          << fmt("%.3g", F["max_abs_error"].get<double>()) << " | ";
        if (const auto It = R.find("reassociate"); It != R.end())
          O << (*It)["bytes_per_pixel"].get<unsigned>() << " B, "
            << ratio((*It)["ratio"].get<double>()) << "x, "
            << fmt("%.3g", (*It)["max_abs_error"].get<double>()) << " ("
            << fmt("%.0f", (*It)["max_ulp_error"].get<double>()) << " ULP)";
        else
          O << "as exact";
        O << " |\n";
      }
      std::string Unspecialized;
      for (const Json &R : Sh["rows"])
        if (readerIsOriginal(R["exact"]))
          Unspecialized += std::string(Unspecialized.empty() ? "" : "; ") +
                           R["param"].get<std::string>() + ": " +
                           R["exact"].value("reason", std::string());
      if (!Unspecialized.empty())
        O << "\nThe reader is the original shader for " << Unspecialized
          << ".\n";
      auto [Lo, Hi] = ratioRange(Sh["rows"], "exact");
      auto [PLo, PHi] = PaperRange.at(Name);
      O << "\nOurs (exact): ratios " << ratio(Lo) << " to " << ratio(Hi);
      for (const PaperThreshold &PT : PaperThresholds.at(Name))
        O << "; " << countAtLeast(Sh["rows"], "exact", PT.Ratio) << " of "
          << Sh["rows"].size() << " at least " << fmt("%g", PT.Ratio) << "x";
      O << ". The paper: " << fmt("%.1f", PLo) << " to " << fmt("%.1f", PHi);
      for (const PaperThreshold &PT : PaperThresholds.at(Name))
        O << "; " << PT.Count << " at least " << fmt("%g", PT.Ratio) << "x";
      O << (IsTexture
                ? " (Table 1, 320x243 on a 90 MHz Pentium).\n\n"
                : ". The paper gives no per-parameter Phong numbers in its "
                  "text (Figure 7 is a chart; the table of absolute data for "
                  "Phong is omitted), only these statements.\n\n");
    }
  }

  O << "## Strips around the shader's loops\n\n"
    << "The exact user shader with its pixel loop in strips around the "
       "shader's uniform loops (the default) and without (the pixel loop as "
       "one scalar loop around them), on the floor, timed interleaved; the "
       "loader and the readers that keep the loop gain alike "
       "(docs/runtime.md). Phong has no loop and is the same code either "
       "way.\n\n"
    << "| Size | Shader | With strips | Without | Speedup | Same bits |\n"
       "| --- | --- | ---: | ---: | ---: | :---: |\n";
  for (const Json &Res : Results["resolutions"])
    for (const Json &Sh : Res["shaders"]) {
      const Json &St = Sh["strips"];
      O << "| " << Res["width"].get<int>() << "x" << Res["height"].get<int>()
        << " | " << Sh["title"].get<std::string>() << " | "
        << msStats(St["strips_ms"]) << " | " << msStats(St["no_strips_ms"])
        << " | " << ratio(St["speedup"].get<double>()) << "x | "
        << (St["same_bits"].get<bool>() ? "yes" : "**NO**") << " |\n";
    }
  O << "\n";

  for (const Variant &Va : variants()) {
    O << "## " << Va.Section << "\n\n";
    const Json &First = Results["resolutions"][0]["shaders"][0][Va.Key];
    if (First.contains("skipped")) {
      O << "Not measured: " << First["skipped"].get<std::string>() << ".\n\n";
      continue;
    }
    std::vector<double> All;
    for (const Json &Res : Results["resolutions"])
      for (const Json &Sh : Res["shaders"])
        for (const Json &R : Sh[Va.Key]["rows"])
          All.push_back(R["speedup"].get<double>());
    std::sort(All.begin(), All.end());
    unsigned Faster =
        std::count_if(All.begin(), All.end(), [](double V) { return V > 1.0; });
    O << Va.Intro << " Every exact kernel of the tables above that is not "
      << "the original (and the original), compiled both ways and timed "
         "interleaved in the same run. The speedup is the "
      << Va.Other << " time over the " << Va.Default
      << " one; above 1, the default is faster. Over all " << All.size()
      << " rows: median " << ratio(All[All.size() / 2]) << "x, "
      << ratio(All.front()) << "x to " << ratio(All.back()) << "x, faster in "
      << Faster << ".\n\n"
      << "| Size | Shader | Kernel | " << Va.Default << " | " << Va.Other
      << " | Speedup | Same bits |\n"
         "| --- | --- | --- | ---: | ---: | ---: | :---: |\n";
    for (const Json &Res : Results["resolutions"])
      for (const Json &Sh : Res["shaders"])
        for (const Json &R : Sh[Va.Key]["rows"])
          O << "| " << Res["width"].get<int>() << "x"
            << Res["height"].get<int>() << " | "
            << Sh["title"].get<std::string>() << " | "
            << R["kernel"].get<std::string>() << " | "
            << msStats(R["default_ms"]) << " | " << msStats(R["variant_ms"])
            << " | " << ratio(R["speedup"].get<double>()) << "x | "
            << (R["same_bits"].get<bool>() ? "yes" : "**NO**") << " |\n";
    O << "\n";
  }

  const Json &FS = Results["fullscreen"];
  O << "## Phong, full screen " << FS["width"].get<int>() << "x"
    << FS["height"].get<int>() << " (" << FS["pixels"].get<size_t>()
    << " pixels)\n\n"
    << "One Phong object covers every pixel (a plane seen from above), with "
       "the values of "
    << FS["values_from"].get<std::string>()
    << ". Exact and fast mode side by side.\n\n"
    << "| Parameter | User shader | Fast user shader | Cache loader | Cache "
       "reader | Ratio | Fast reader | Fast ratio | B/px | Verified | Fast max "
       "error |\n| --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: "
       "| :---: | ---: |\n";
  for (const Json &R : FS["rows"]) {
    const Json &E = R["exact"], &F = R["fast"];
    O << "| " << R["param"].get<std::string>() << " | "
      << msStats(E["original_ms"]) << " | " << msStats(F["original_ms"])
      << " | " << msStats(E["loader_ms"]) << " | " << msStats(E["reader_ms"])
      << " | " << ratio(E["ratio"].get<double>()) << " | "
      << ms(F["reader_ms"]["median"].get<double>()) << " | "
      << ratio(F["ratio"].get<double>()) << " | "
      << E["bytes_per_pixel"].get<unsigned>()
      << (readerIsOriginal(E) ? " (reader = original)" : "") << " | "
      << (E["verified"].get<bool>() ? "yes" : "**NO**") << " | "
      << fmt("%.3g", F["max_abs_error"].get<double>()) << " |\n";
  }
  if (Results.contains("textured")) {
    O << "\n## The textured scene\n\n"
      << "`shaders/textured.c` on the objects of `scenes/textured`, exact "
         "mode, with the scene's values and images (its Texture parameters "
         "are swapped, not dragged, so they have no rows). Lookups: the "
         "share of the user shader's time that its texture lookups take, "
         "(with images - without) / with, where without binds no image and "
         "each lookup returns at once.\n";
    for (const Json &Res : Results["textured"]["resolutions"])
      for (const Json &Obj : Res["objects"]) {
        O << "\n### " << Obj["object"].get<std::string>() << ", "
          << Res["width"].get<int>() << "x" << Res["height"].get<int>() << " ("
          << Obj["pixels"].get<size_t>() << " pixels)\n\n"
          << "User shader " << msStats(Obj["original_ms"]) << " ms, without "
          << "images " << msStats(Obj["no_images_original_ms"])
          << " ms: lookups "
          << fmt("%.0f", 100 * Obj["lookup_share"].get<double>())
          << "% of the user shader.\n\n"
          << "| Parameter | User shader | Cache loader | Cache reader | "
             "Ratio | B/px | Verified |\n| --- | ---: | ---: | ---: | ---: "
             "| ---: | :---: |\n";
        for (const Json &R : Obj["rows"]) {
          const Json &E = R["exact"];
          O << "| " << R["param"].get<std::string>() << " | "
            << msStats(E["original_ms"]) << " | " << msStats(E["loader_ms"])
            << " | " << msStats(E["reader_ms"]) << " | "
            << ratio(E["ratio"].get<double>()) << " | "
            << E["bytes_per_pixel"].get<unsigned>() << " | "
            << (E["verified"].get<bool>() ? "yes" : "**NO**") << " |\n";
        }
      }
  }
  const Json &RT = FS["routines"];
  O << "\n## Library routines, full screen\n\n"
    << "A shader per routine that calls it once per pixel of the full "
       "screen, on an argument made from the pixel's world position p and a "
       "slider s; the original kernel, exact and fast taking turns, median "
       "of at least "
    << Results["runs"].get<int>() << " runs each (more where those took under "
    << fmt("%.1f", MinRowSeconds) << " s, up to " << MaxRoundsPerRun
    << " times as many; `runs` in results.json). ns/call is per call per "
       "hardware thread ("
    << RT["threads"].get<unsigned>()
    << "), beyond the shader `none` that makes the argument and calls "
       "nothing.\n\n"
    << "| Routine | Call | Exact ms | Exact ns/call | Fast ms | Fast ns/call "
       "|\n| --- | --- | ---: | ---: | ---: | ---: |\n";
  for (const Json &R : RT["rows"])
    O << "| " << R["routine"].get<std::string>() << " | `"
      << R["call"].get<std::string>() << "` | " << msStats(R["exact"]["ms"])
      << " | " << fmt("%.1f", R["exact"]["ns_per_call"].get<double>()) << " | "
      << msStats(R["fast"]["ms"]) << " | "
      << fmt("%.1f", R["fast"]["ns_per_call"].get<double>()) << " |\n";
  O << "\n";

  O << "## Specialization latency by phase (ms)\n\n"
    << "Cold compiles with the disk cache off; in exact mode the sample of "
       "median total of "
    << ColdSamples
    << " cold compiles, each in an engine of its own (all of them in "
       "`total_ms_samples` in results.json). Front end (once per shader, "
       "`Shader::timings()`): ";
  bool First = true;
  for (const Json &Sp : Results["specialization"]) {
    O << (First ? "" : "; ") << Sp["title"].get<std::string>() << " clang "
      << ms(Sp["frontend"]["clang_ms"].get<double>()) << " + canonicalize "
      << ms(Sp["frontend"]["canonicalize_ms"].get<double>());
    First = false;
  }
  O << ".\n\n";
  for (const Json &Sp : Results["specialization"]) {
    O << "| " << Sp["title"].get<std::string>()
      << " parameter | Analysis+split | Optimization | JIT link | "
         "Engine::specialize | Fast: analysis | optimization | link | total "
         "|\n| --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: "
         "|\n";
    for (const Json &R : Sp["params"]) {
      O << "| " << R["param"].get<std::string>();
      for (const char *Mode : ModeNames) {
        const Json &T = R[Mode];
        O << " | " << ms(T["analysis_ms"].get<double>()) << " | "
          << ms(T["optimize_ms"].get<double>()) << " | "
          << ms(T["link_ms"].get<double>()) << " | "
          << ms(T["total_ms"].get<double>());
      }
      O << " |\n";
    }
    O << "\n";
  }
  const Json &Lat = Results["latency"];
  O << "## Specialization latency, " << Lat["shader"].get<std::string>() << " `"
    << Lat["param"].get<std::string>() << "` (ms)\n\n"
    << "| Path | Median | Min | Max | Runs |\n| --- | ---: | ---: | ---: | "
       "---: |\n";
  for (auto [Key, What] :
       {std::pair{"cold_ms", "cold (fresh engine, no disk)"},
        std::pair{"warm_memory_ms", "warm (second specialize, from memory)"},
        std::pair{"disk_ms", "disk (new engine, entry written by another)"}}) {
    const Json &S = Lat[Key];
    O << "| " << What << " | " << ms(S["median"].get<double>()) << " | "
      << ms(S["min"].get<double>()) << " | " << ms(S["max"].get<double>())
      << " | " << S["runs"].get<size_t>() << " |\n";
  }

  O << "\nFrom disk: " << Lat["disk_hits"].get<unsigned>() << " disk hits and "
    << Lat["disk_compiles"].get<unsigned>() << " compiles in "
    << Lat["disk_ms"]["runs"].get<size_t>()
    << " new engines; the last one's loader and reader, run on the floor at "
       "320x243, "
    << (Lat["disk_verified"].get<bool>() ? "match" : "**do not match**")
    << " the original bit for bit.\n";
  O << "\n## Targets\n\n";
  unsigned Met = 0, Total = 0;
  for (const Json &T : Results["targets"]) {
    Met += T["met"].get<bool>();
    ++Total;
  }
  O << Met << " of " << Total << " met.\n\n"
    << "| Target | Goal | Measured | |\n| --- | --- | --- | --- |\n";
  for (const Json &T : Results["targets"])
    O << "| " << T["name"].get<std::string>() << " | "
      << T["goal"].get<std::string>() << " | " << T["shown"].get<std::string>()
      << " | " << (T["met"].get<bool>() ? "met" : "**missed**") << " |\n";
  return O.str();
}

/// Runs bench/plot.py with a Python that has matplotlib; returns a note
/// saying what happened.
std::string plotFigures(const std::string &OutDir, bool &Made) {
  Made = false;
  std::string Script = std::string(SHADERJIT_BENCH_DIR) + "/plot.py";
  if (!std::filesystem::exists(Script))
    Script = "bench/plot.py";
  if (!std::filesystem::exists(Script))
    return "figures not made: bench/plot.py not found";
  // A python3 on PATH may lack matplotlib (a pyenv shim); Debian's has it
  // once scripts/setup.sh installed python3-matplotlib.
  for (const char *Py : {"python3", "/usr/bin/python3"}) {
    std::string Probe =
        std::string(Py) + " -c 'import matplotlib' >/dev/null 2>&1";
    if (std::system(Probe.c_str()) != 0)
      continue;
    std::string Cmd = std::string(Py) + " '" + Script + "' '" + OutDir +
                      "/results.json' '" + OutDir + "'";
    if (std::system(Cmd.c_str()) == 0) {
      Made = true;
      return std::string("figures made by ") + Py + " " + Script;
    }
    return std::string("figures not made: ") + Cmd + " failed";
  }
  return "figures not made: no python3 with matplotlib (run "
         "scripts/setup.sh, then python3 bench/plot.py " +
         OutDir + "/results.json " + OutDir + ")";
}

} // namespace

int runBench(const BenchOptions &O) {
  Stopwatch Start;
  std::string LoadStart = loadAverage();
  std::string Command = "shaderjit bench";
  if (O.Width)
    Command += " --width " + std::to_string(O.Width) + " --height " +
               std::to_string(O.Height);
  Command += " --runs " + std::to_string(O.Runs) + " --out " + O.OutDir;
  if (O.Quick)
    Command += " --quick";

  std::vector<std::pair<int, int>> Sizes;
  if (O.Width)
    Sizes.push_back({O.Width, O.Height});
  else if (O.Quick)
    Sizes.push_back({320, 243});
  else
    Sizes = {{320, 243}, {1920, 1080}};

  std::error_code EC;
  std::filesystem::create_directories(O.OutDir, EC);
  if (EC)
    return fail({Diagnostic::error(O.OutDir, "cannot create the output "
                                             "folder: " +
                                                 EC.message())});

  Scene Sc = defaultScene();
  auto Shading = prepareShading(Sc);
  if (!Shading)
    return fail(Shading.diagnostics());

  // The floor, and the largest Phong object at the paper's size (its values
  // drive Phong on the floor's pixels).
  auto G0 = renderGBuffer(Sc, 320, 243);
  if (!G0)
    return fail(G0.diagnostics());
  std::vector<size_t> Count(Shading->size() + 1, 0);
  for (uint32_t Id : G0->ObjectId)
    if (Id != NoObject && Id <= Shading->size())
      ++Count[Id];
  int FloorIndex = -1, PhongIndex = -1;
  for (size_t K = 0; K < Shading->size(); ++K) {
    const ObjectShading &OS = (*Shading)[K];
    if (OS.Name == "floor")
      FloorIndex = int(K);
    else if (OS.Program->name() == "Phong" &&
             (PhongIndex < 0 || Count[K + 1] > Count[PhongIndex + 1]))
      PhongIndex = int(K);
  }
  if (FloorIndex < 0 || PhongIndex < 0)
    return fail({Diagnostic::error("bench", "the default scene has no floor "
                                            "or no Phong object")});

  BenchShader Shaders[2];
  Shaders[0].Name = "phong";
  Shaders[0].Title = "Phong";
  Shaders[0].Program = (*Shading)[PhongIndex].Program;
  Shaders[0].Values = (*Shading)[PhongIndex].Params;
  Shaders[0].ValuesFrom = (*Shading)[PhongIndex].Name;
  Shaders[1].Name = "texture";
  Shaders[1].Title = "Texture";
  Shaders[1].Program = (*Shading)[FloorIndex].Program;
  Shaders[1].Values = (*Shading)[FloorIndex].Params;
  Shaders[1].ValuesFrom = "floor";

  printf("shaderjit bench: %s\n", Command.c_str());
  // The bandwidth is measured before and after each resolution's block; the
  // floor uses the best median seen, so that load from other processes
  // during one measurement does not lower the floor.
  std::vector<Bandwidth> Bandwidths;
  auto MeasureBandwidth = [&](std::string When) {
    printf("copy bandwidth (%s): ", When.c_str());
    fflush(stdout);
    Bandwidths.push_back(
        measureBandwidth(When, BandwidthBytes, O.Quick ? 3 : 11));
    const Bandwidth &B = Bandwidths.back();
    printf("%.1f GB/s on one thread, %.1f GB/s on %u threads; reads alone "
           "(plain loads) %.1f GB/s\n",
           B.OneThreadGBs, B.AllThreadsGBs, B.Threads, B.ReadGBs);
  };
  MeasureBandwidth("start");

  // Cold compiles: one engine without a disk cache, each key compiled once;
  // in exact mode ColdSamples - 1 more engines each compile every key again
  // (after the original, as in the first), so that one pause of the shared
  // machine cannot decide a parameter's latency.
  printf("compiling %zu + %zu specializations, exact and fast...\n",
         Shaders[0].Program->params().size(),
         Shaders[1].Program->params().size());
  fflush(stdout);
  EngineOptions NoDisk;
  NoDisk.DiskCache = false;
  Engine E(NoDisk);
  const std::vector<Variant> Variants = variants();
  Json Specialization = Json::array();
  for (BenchShader &BS : Shaders) {
    Json Sp;
    Sp["shader"] = BS.Name;
    Sp["title"] = BS.Title;
    Sp["frontend"] = {
        {"clang_ms", BS.Program->timings().Clang * 1e3},
        {"canonicalize_ms", BS.Program->timings().Canonicalize * 1e3}};
    Json Rows = Json::array();
    for (const ParamInfo &P : BS.Program->params())
      Rows.push_back(Json{{"param", P.Name}});
    for (int Mode = 0; Mode <= ReassociateMode; ++Mode) {
      KernelConfig Config;
      Config.Fast = Mode == 1;
      Config.Reassociate = Mode == ReassociateMode;
      auto Orig = E.original(*BS.Program, Config);
      if (!Orig)
        return fail(Orig.diagnostics());
      BS.Original[Mode] = *Orig;
      SpecializeOptions SO;
      SO.Kernel = Config;
      const std::vector<ParamInfo> &Params = BS.Program->params();
      // Per parameter, each sample's (total, phases).
      std::vector<std::vector<std::pair<double, SpecializeTimings>>> Samples(
          Params.size());
      int NumSamples = Mode == 0 ? ColdSamples : 1;
      for (int Sample = 0; Sample < NumSamples; ++Sample) {
        std::unique_ptr<Engine> Again;
        if (Sample > 0) {
          Again = std::make_unique<Engine>(NoDisk);
          if (auto AgainOriginal = Again->original(*BS.Program, Config);
              !AgainOriginal)
            return fail(AgainOriginal.diagnostics());
        }
        Engine &Into = Sample > 0 ? *Again : E;
        for (size_t K = 0; K < Params.size(); ++K) {
          Stopwatch T0;
          auto Spec = Into.specialize(*BS.Program, {Params[K].Name}, SO);
          double Total = T0.milliseconds();
          if (!Spec)
            return fail(Spec.diagnostics());
          if (Sample == 0)
            BS.Specs[Mode].push_back(*Spec);
          Samples[K].push_back({Total, (*Spec)->info().Timings});
        }
      }
      for (size_t K = 0; K < Params.size(); ++K) {
        auto &S = Samples[K];
        std::sort(S.begin(), S.end(), [](const auto &A, const auto &B) {
          return A.first < B.first;
        });
        const auto &[Total, T] = S[S.size() / 2];
        Json All = Json::array();
        for (const auto &X : S)
          All.push_back(X.first);
        Rows[K][modeKey(Mode)] = {{"analysis_ms", T.Analysis * 1e3},
                                  {"optimize_ms", T.Optimize * 1e3},
                                  {"link_ms", T.Link * 1e3},
                                  {"total_ms", Total},
                                  {"total_ms_samples", std::move(All)}};
      }
    }
    Sp["params"] = std::move(Rows);
    Specialization.push_back(std::move(Sp));
    // The variant tables' kernels (not in the latency rows).
    BS.Variants.resize(Variants.size());
    for (size_t V = 0; V < Variants.size(); ++V) {
      if (!Variants[V].Skipped.empty())
        continue;
      auto Orig = E.original(*BS.Program, Variants[V].Config);
      if (!Orig)
        return fail(Orig.diagnostics());
      BS.Variants[V].Original = *Orig;
      SpecializeOptions SO;
      SO.Kernel = Variants[V].Config;
      for (const ParamInfo &P : BS.Program->params()) {
        auto Spec = E.specialize(*BS.Program, {P.Name}, SO);
        if (!Spec)
          return fail(Spec.diagnostics());
        BS.Variants[V].Specs.push_back(*Spec);
      }
    }
  }

  Json Resolutions = Json::array();
  for (auto [W, H] : Sizes) {
    auto G = renderGBuffer(Sc, W, H);
    if (!G)
      return fail(G.diagnostics());
    uint32_t FloorId = uint32_t(FloorIndex + 1);
    PixelSpan Span = gatherPixels(*G, FloorId);
    const ObjectGeometry &Geometry = G->Objects[FloorIndex];
    printf("%dx%d: %zu floor pixels\n", W, H, Span.size());
    Json Res;
    Res["width"] = W;
    Res["height"] = H;
    Res["pixels"] = Span.size();
    Json ShaderResults = Json::array();
    for (const BenchShader &BS : Shaders) {
      Json Sh;
      Sh["shader"] = BS.Name;
      Sh["title"] = BS.Title;
      Sh["object"] = "floor";
      Sh["values_from"] = BS.ValuesFrom;
      Sh["note"] =
          BS.Name == "texture"
              ? std::string("Texture on the floor, with the scene's values "
                            "(amplitude 12, the rest the defaults).")
              : "Phong on the floor's pixels (the floor's span shaded by the "
                "Phong shader), with the values of the largest Phong object, " +
                    BS.ValuesFrom + ".";
      Json Rows = Json::array();
      for (size_t K = 0; K < BS.Program->params().size(); ++K) {
        const std::string &Param = BS.Program->params()[K].Name;
        Json Row;
        Row["param"] = Param;
        if (BS.Name == "texture") {
          const PaperRow *PR = paperRow(Param);
          Row["paper_ratio"] = PR ? Json(PR->Ratio) : Json();
        }
        ColourPlanes ExactOriginal;
        for (int Mode = 0; Mode < 2; ++Mode)
          Row[ModeNames[Mode]] =
              benchRow(BS, K, Mode, Span, Geometry, O.Runs, &ExactOriginal);
        if (BS.Specs[ReassociateMode][K]->info().BytesPerPixel !=
            BS.Specs[0][K]->info().BytesPerPixel)
          Row[modeKey(ReassociateMode)] = benchRow(
              BS, K, ReassociateMode, Span, Geometry, O.Runs, &ExactOriginal);
        printRow(BS.Name, Param, Row["exact"]);
        Rows.push_back(std::move(Row));
      }
      Sh["rows"] = std::move(Rows);
      auto Strips = benchStrips(E, BS, Span, Geometry, O.Runs);
      if (!Strips)
        return fail(Strips.diagnostics());
      printf("  %-8s original with strips %s ms, without %s ms: %sx, %s\n",
             BS.Name.c_str(), ms((*Strips)["strips_ms"]["median"]).c_str(),
             ms((*Strips)["no_strips_ms"]["median"]).c_str(),
             ratio((*Strips)["speedup"]).c_str(),
             (*Strips)["same_bits"].get<bool>() ? "same bits" : "BITS DIFFER");
      Sh["strips"] = std::move(*Strips);
      for (size_t V = 0; V < Variants.size(); ++V) {
        Sh[Variants[V].Key] = benchVariant(BS, Variants[V], BS.Variants[V],
                                           Span, Geometry, O.Runs);
        printVariant(BS.Name, Variants[V], Sh[Variants[V].Key]);
      }
      ShaderResults.push_back(std::move(Sh));
    }
    Res["shaders"] = std::move(ShaderResults);
    Resolutions.push_back(std::move(Res));
    MeasureBandwidth("after " + std::to_string(W) + "x" + std::to_string(H));
  }

  // At the first size only: a lookup costs about a microsecond, and the
  // table's rows at 1920x1080 would take minutes each.
  printf("the textured scene:\n");
  auto Textured = benchTextured(E, {Sizes.front()}, O.Runs);
  if (!Textured)
    return fail(Textured.diagnostics());

  // The full-screen case and the library routines, at the largest size.
  auto [FullW, FullH] = Sizes.back();
  Json FullScreen;
  {
    auto FS = parseScene(fullScreenScene(FullW, FullH), "fullscreen", "");
    if (!FS)
      return fail(FS.diagnostics());
    auto G = renderGBuffer(*FS, FullW, FullH);
    if (!G)
      return fail(G.diagnostics());
    PixelSpan Span = gatherPixels(*G, 1);
    const ObjectGeometry &Geometry = G->Objects[0];
    printf("full screen %dx%d: %zu Phong pixels\n", FullW, FullH, Span.size());
    FullScreen["width"] = FullW;
    FullScreen["height"] = FullH;
    FullScreen["pixels"] = Span.size();
    FullScreen["values_from"] = Shaders[0].ValuesFrom;
    Json Rows = Json::array();
    const BenchShader &BS = Shaders[0];
    for (size_t K = 0; K < BS.Program->params().size(); ++K) {
      Json Row;
      Row["param"] = BS.Program->params()[K].Name;
      ColourPlanes ExactOriginal;
      for (int Mode = 0; Mode < 2; ++Mode)
        Row[ModeNames[Mode]] =
            benchRow(BS, K, Mode, Span, Geometry, O.Runs, &ExactOriginal);
      const Json &Ex = Row["exact"], &Fa = Row["fast"];
      printf("  phong    %-10s orig %9s (fast %9s)  reader %9s (fast %9s)  "
             "%7sx  %s\n",
             Row["param"].get<std::string>().c_str(),
             ms(Ex["original_ms"]["median"].get<double>()).c_str(),
             ms(Fa["original_ms"]["median"].get<double>()).c_str(),
             ms(Ex["reader_ms"]["median"].get<double>()).c_str(),
             ms(Fa["reader_ms"]["median"].get<double>()).c_str(),
             ratio(Ex["ratio"].get<double>()).c_str(),
             Ex["verified"].get<bool>() ? "verified" : "NOT VERIFIED");
      fflush(stdout);
      Rows.push_back(std::move(Row));
    }
    FullScreen["rows"] = std::move(Rows);

    printf("library routines on the full screen...\n");
    fflush(stdout);
    auto RJ = benchRoutines(E, Span, Geometry, O.Runs);
    if (!RJ)
      return fail(RJ.diagnostics());
    FullScreen["routines"] = std::move(*RJ);
    for (const Json &R : FullScreen["routines"]["rows"])
      printf("  %-6s exact %9s ms %7.1f ns/call   fast %9s ms %7.1f ns/call\n",
             R["routine"].get<std::string>().c_str(),
             ms(R["exact"]["ms"]["median"].get<double>()).c_str(),
             R["exact"]["ns_per_call"].get<double>(),
             ms(R["fast"]["ms"]["median"].get<double>()).c_str(),
             R["fast"]["ns_per_call"].get<double>());
  }

  // Latency of one Phong parameter, the paper's running example.
  printf("specialization latency...\n");
  fflush(stdout);
  const std::string LatencyParam = "specular";
  const Shader &LatencyShader = *Shaders[0].Program;
  int ColdReps = O.Quick ? 3 : 11, WarmReps = O.Quick ? 21 : 1001,
      DiskReps = O.Quick ? 3 : 11;
  std::vector<double> Cold, Warm, Disk;
  for (int R = 0; R < ColdReps; ++R) {
    Engine Fresh(NoDisk);
    Stopwatch T0;
    auto S = Fresh.specialize(LatencyShader, {LatencyParam});
    Cold.push_back(T0.milliseconds());
    if (!S)
      return fail(S.diagnostics());
    if (R == 0)
      for (int K = 0; K < WarmReps; ++K) {
        Stopwatch T1;
        auto Again = Fresh.specialize(LatencyShader, {LatencyParam});
        Warm.push_back(T1.milliseconds());
        if (!Again)
          return fail(Again.diagnostics());
      }
  }
  std::string TempTemplate =
      (std::filesystem::temp_directory_path() / "shaderjit-bench-XXXXXX")
          .string();
  if (!mkdtemp(TempTemplate.data()))
    return fail({Diagnostic::error(TempTemplate, "cannot create a temporary "
                                                 "folder")});
  unsigned DiskHits = 0, DiskCompiles = 0;
  bool DiskVerified = false;
  {
    EngineOptions WithDisk;
    WithDisk.CacheDir = TempTemplate;
    {
      Engine Writer(WithDisk);
      auto S = Writer.specialize(LatencyShader, {LatencyParam});
      if (!S)
        return fail(S.diagnostics());
    }
    for (int R = 0; R < DiskReps; ++R) {
      Engine Reader(WithDisk);
      Stopwatch T0;
      auto S = Reader.specialize(LatencyShader, {LatencyParam});
      Disk.push_back(T0.milliseconds());
      if (!S)
        return fail(S.diagnostics());
      DiskHits += Reader.stats().DiskHits;
      DiskCompiles += Reader.stats().Compiles;
      // The linked kernels must work: loader and reader loaded from disk
      // against the original, on the floor at the paper's size.
      if (R == DiskReps - 1) {
        PixelSpan Span = gatherPixels(*G0, uint32_t(FloorIndex + 1));
        std::vector<double> Loaded = Shaders[0].Values, Moved = Loaded;
        int K = LatencyShader.findParam(LatencyParam);
        Moved[K] = movedValue(LatencyShader.params()[K], Loaded[K]);
        auto Check =
            checkSpecialization(**S, *Shaders[0].Original[0], Span,
                                G0->Objects[FloorIndex], Loaded, {Moved});
        DiskVerified = Check && Check->exact();
      }
    }
  }
  std::filesystem::remove_all(TempTemplate, EC);

  Json Results;
  Results["command"] = Command;
  Results["version"] = std::string(version());
  Results["machine"] = {{"cpu", cpuModel()},
                        {"cores", std::thread::hardware_concurrency()},
                        {"load_average_start", LoadStart},
                        {"load_average_end", loadAverage()}};
  Results["runs"] = O.Runs;
  Results["quick"] = O.Quick;
  double FloorGBs = 0;
  Json Batches = Json::array();
  for (const Bandwidth &B : Bandwidths) {
    FloorGBs = std::max({FloorGBs, B.OneThreadGBs, B.AllThreadsGBs});
    Batches.push_back(toJson(B));
  }
  addFloors(Resolutions, FloorGBs * 1e9);
  Results["bandwidth"] = {
      {"buffer_bytes", BandwidthBytes},
      {"threads", Bandwidths.front().Threads},
      {"method",
       "memcpy of a 256 MiB buffer into another (both planes on large "
       "pages, as the kernels' are), counted as 2 x 256 MiB "
       "(read + write) per copy; median of the copies of a batch after a "
       "warm-up copy; on one thread, and on every hardware thread at once "
       "(each copying a 256 MiB buffer of its own); a batch before and "
       "after each resolution; the floor uses the largest median"},
      {"batches", std::move(Batches)},
      {"floor_gbs", FloorGBs}};
  Results["paper"] = {
      {"citation", "B. Guenter, T. B. Knoblock, E. Ruf, \"Specializing "
                   "Shaders\", SIGGRAPH 95, section 4.1, Table 1 and "
                   "Figures 7-8"},
      {"phong", "ratios 1.4 to 7.4; 7 of 10 parameters at least 3x, 6 at "
                "least 7x (no per-parameter numbers in the text)"},
      {"texture", "ratios 1.0 to 97.0; 14 of 18 parameters at least 25x, 9 "
                  "at least 90x (Table 1)"}};
  Results["specialization"] = std::move(Specialization);
  Results["resolutions"] = std::move(Resolutions);
  Results["fullscreen"] = std::move(FullScreen);
  Results["textured"] = std::move(*Textured);
  Results["latency"] = {{"shader", "phong"},
                        {"param", LatencyParam},
                        {"cold_ms", toJson(summarize(Cold))},
                        {"warm_memory_ms", toJson(summarize(Warm))},
                        {"disk_ms", toJson(summarize(Disk))},
                        {"disk_hits", DiskHits},
                        {"disk_compiles", DiskCompiles},
                        {"disk_verified", DiskVerified}};
  Results["targets"] = evaluateTargets(Results);
  Results["seconds"] = Start.seconds();

  std::string JsonPath = O.OutDir + "/results.json";
  {
    std::ofstream Out(JsonPath);
    Out << Results.dump(2) << "\n";
    if (!Out)
      return fail({Diagnostic::error(JsonPath, "cannot write")});
  }
  bool Made = false;
  std::string PlotNote = plotFigures(O.OutDir, Made);
  Results["figures"] = {{"made", Made}, {"note", PlotNote}};
  {
    // Again, with the figures' outcome.
    std::ofstream Out(JsonPath);
    Out << Results.dump(2) << "\n";
  }
  std::string MdPath = O.OutDir + "/results.md";
  {
    std::ofstream Out(MdPath);
    Out << markdown(Results);
    if (Made)
      Out << "\n![Figure 7: Phong](figure7.png)\n\n![Figure 8: "
             "Texture](figure8.png)\n";
    if (!Out)
      return fail({Diagnostic::error(MdPath, "cannot write")});
  }

  unsigned Met = 0, Total = 0, Unverified = 0;
  for (const Json &T : Results["targets"]) {
    Met += T["met"].get<bool>();
    ++Total;
  }
  for (const Json &Res : Results["resolutions"])
    for (const Json &Sh : Res["shaders"])
      for (const Json &R : Sh["rows"])
        Unverified += !R["exact"]["verified"].get<bool>();
  for (const Json &R : Results["fullscreen"]["rows"])
    Unverified += !R["exact"]["verified"].get<bool>();
  for (const Json &Res : Results["textured"]["resolutions"])
    for (const Json &Obj : Res["objects"])
      for (const Json &R : Obj["rows"])
        Unverified += !R["exact"]["verified"].get<bool>();
  printf("latency (phong %s): cold %s ms, warm %s ms, disk %s ms (%u disk "
         "hits)\n",
         LatencyParam.c_str(), ms(summarize(Cold).Median).c_str(),
         ms(summarize(Warm).Median).c_str(), ms(summarize(Disk).Median).c_str(),
         DiskHits);
  printf("targets: %u of %u met\n%s\nwrote %s, %s (%.0f s)\n", Met, Total,
         PlotNote.c_str(), JsonPath.c_str(), MdPath.c_str(), Start.seconds());
  if (Unverified)
    printf("%u rows DID NOT VERIFY against the original shader\n", Unverified);
  if (!DiskVerified)
    printf("the specialization loaded from disk DID NOT VERIFY\n");
  return Unverified || !DiskVerified ? 1 : 0;
}

} // namespace tool
} // namespace shaderjit
