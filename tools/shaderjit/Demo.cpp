//===- Demo.cpp - shaderjit demo: the paper's experiment on the default scene
//===//
///
/// \file
/// For each object of the default scene and each parameter of its shader:
/// select the parameter, move it through a few values (the loader shades
/// the first frame; the session then times the reader against the
/// unspecialized shader and keeps the faster), check every image against
/// the unspecialized shader's, and print one line: the reader's speedup,
/// and the slider's (the original's time over that of whichever shades it;
/// while the session is still measuring, over that of its updates). Each
/// speedup is the median over updates of the original's time at that
/// update's values (the mean of a run just before the update and one just
/// after it) over the time of the kernel that shaded it.
/// Then write the paper's Plates 1 and 2: the floor's amplitude at 12, then
/// 6.
///
//===----------------------------------------------------------------------===//

#include "Commands.h"

#include "shaderjit/Engine.h"
#include "shaderjit/Image.h"
#include "shaderjit/Session.h"
#include "shaderjit/Timing.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <optional>

namespace shaderjit {
namespace tool {

namespace {

double median(std::vector<double> V) {
  if (V.empty())
    return 0;
  std::sort(V.begin(), V.end());
  size_t N = V.size();
  return N % 2 ? V[N / 2] : 0.5 * (V[N / 2 - 1] + V[N / 2]);
}

/// Slider positions spread over the parameter's range.
std::vector<double> sliderValues(const ParamInfo &P, int N) {
  std::vector<double> V;
  for (int K = 0; K < N; ++K)
    V.push_back(P.at((K + 0.5) / N));
  return V;
}

/// Does the session's image hold exactly the original shader's colours on
/// the span?
bool matchesOriginal(const Session &S, const PixelSpan &Span,
                     const ColourPlanes &Want) {
  const std::vector<float> &RGB = S.image().RGB;
  for (size_t K = 0; K < Span.size(); ++K) {
    const float *Px = &RGB[size_t(Span.PixelIndex[K]) * 3];
    if (std::memcmp(&Px[0], &Want.Rf[K], 4) ||
        std::memcmp(&Px[1], &Want.Gf[K], 4) ||
        std::memcmp(&Px[2], &Want.Bf[K], 4))
      return false;
  }
  return true;
}

/// Which kernel shades the slider: the reader, the original because it
/// measured faster, the original because the reader is its code, or both
/// in turn while the session is still measuring them.
const char *shadesName(const Specialization *Sp,
                       std::optional<FrameSource> Chosen) {
  if (Sp && (Sp->info().ReaderIsOriginal || Sp->info().Unspecialized))
    return "=original";
  if (!Chosen)
    return "measuring";
  return *Chosen == FrameSource::Reader ? "reader" : "original";
}

} // namespace

int runDemo(const DemoOptions &O) {
  auto Loaded = loadSceneOrDefault(O.ScenePath);
  if (!Loaded)
    return fail(Loaded.diagnostics());
  const Scene &Sc = *Loaded;
  auto Shading = prepareShading(Sc);
  if (!Shading)
    return fail(Shading.diagnostics());
  auto G = renderGBuffer(Sc, O.Width, O.Height);
  if (!G)
    return fail(G.diagnostics());
  std::error_code EC;
  std::filesystem::create_directories(O.OutDir, EC);
  if (EC)
    return fail({Diagnostic::error(O.OutDir, "cannot create the output "
                                             "folder: " +
                                                 EC.message())});

  Engine E;
  SessionOptions SO;
  SO.Asynchronous = false;
  Session S(E, *G, *Shading, SO);
  if (Status St = S.renderAll(); !St)
    return fail(St.diagnostics());
  printf("shaderjit demo: the %s scene at %dx%d, %zu objects\n\n",
         O.ScenePath.empty() ? "default" : O.ScenePath.c_str(), G->Width,
         G->Height, Shading->size());
  printf("%-12s %-10s %9s %9s %9s %7s %6s %-9s %7s  %s\n", "object",
         "parameter", "orig ms", "loader ms", "reader ms", "ratio", "B/px",
         "shades", "slider", "verified");

  bool AllVerified = true;
  for (size_t Obj = 0; Obj < Shading->size(); ++Obj) {
    const ObjectShading &OS = (*Shading)[Obj];
    auto Original = E.original(*OS.Program);
    if (!Original)
      return fail(Original.diagnostics());
    for (const ParamInfo &P : OS.Program->params()) {
      // An image is swapped, not dragged (the viewer does that).
      if (P.Type == ParamInfo::Kind::Texture)
        continue;
      if (Status St = S.selectObject(Obj); !St)
        return fail(St.diagnostics());
      if (Status St = S.selectParams({P.Name}); !St)
        return fail(St.diagnostics());
      if (Status St = S.waitForSpecialization(); !St)
        return fail(St.diagnostics());
      PixelSpan Span = gatherPixels(*G, uint32_t(Obj + 1));
      // Speedups are paired: the original at each update's values over the
      // kernel that shaded that update (a shader's cost can move with the
      // value, as a texture's footprint does).
      std::vector<double> ReaderTimes, OriginalTimes, ReaderSpeedups,
          MeasuringSpeedups, ChosenSpeedups;
      double LoaderMs = 0;
      bool Verified = true;
      std::optional<FrameSource> Chosen;
      int Index = OS.Program->findParam(P.Name);
      for (double V : sliderValues(P, O.Values)) {
        // The original runs at the update's values just before the
        // session's update and just after it, and is timed as the mean of
        // the two: a kernel that runs right after another on the same
        // pixels finds its inputs and the thread pool warm, and neither
        // position is favoured.
        std::vector<double> Values = S.objects()[Obj].Params;
        Values[Index] = V;
        std::vector<double> U = makeUniforms(G->Objects[Obj], Values);
        ColourPlanes Want;
        Stopwatch T0;
        if (Status St = (*Original)->run(Span, U, Want); !St)
          return fail(St.diagnostics());
        double BeforeMs = T0.milliseconds();
        if (Status St = S.setValue(P.Name, V); !St)
          return fail(St.diagnostics());
        T0.restart();
        if (Status St = (*Original)->run(Span, U, Want); !St)
          return fail(St.diagnostics());
        double OrigMs = (BeforeMs + T0.milliseconds()) / 2;
        const FrameStats &F = S.lastFrame();
        if (F.RanLoader)
          LoaderMs = F.LoaderSeconds * 1e3;
        double ShadeMs = std::max(F.ShadeSeconds * 1e3, 1e-6);
        // Compiled synchronously: no frame comes from the plain original.
        Verified &= F.Source != FrameSource::Original;
        // The values the session shaded are the ones timed here.
        Verified &= S.objects()[Obj].Params == Values;
        OriginalTimes.push_back(OrigMs);
        Verified &= matchesOriginal(S, Span, Want);
        if (F.Source == FrameSource::Reader) {
          ReaderTimes.push_back(ShadeMs);
          ReaderSpeedups.push_back(OrigMs / ShadeMs);
        }
        if (!F.RanLoader)
          (F.Chosen ? ChosenSpeedups : MeasuringSpeedups)
              .push_back(OrigMs / ShadeMs);
        if (F.Chosen)
          Chosen = F.Source;
      }
      if (Status St = S.resetValues(); !St)
        return fail(St.diagnostics());
      AllVerified &= Verified;
      printf("%-12s %-10s %9.3f %9.3f %9.3f %6.1fx %6u %-9s %6.1fx  %s\n",
             OS.Name.c_str(), P.Name.c_str(), median(OriginalTimes), LoaderMs,
             median(ReaderTimes), median(ReaderSpeedups),
             S.specialization() ? S.specialization()->info().BytesPerPixel : 0,
             shadesName(S.specialization().get(), Chosen),
             // The slider's speed: the chosen kernel's updates once the
             // session has chosen, else the measuring updates'.
             median(Chosen ? ChosenSpeedups : MeasuringSpeedups),
             Verified ? "yes" : "NO");
    }
  }

  // The paper's Plates 1 and 2.
  for (size_t Obj = 0; Obj < Shading->size(); ++Obj) {
    if ((*Shading)[Obj].Name != "floor" ||
        (*Shading)[Obj].Program->findParam("amplitude") < 0)
      continue;
    S.selectObject(Obj);
    S.selectParams({"amplitude"});
    S.waitForSpecialization();
    int Plate = 1;
    for (double Amplitude : {12.0, 6.0}) {
      if (Status St = S.setValue("amplitude", Amplitude); !St)
        return fail(St.diagnostics());
      std::string Path = (std::filesystem::path(O.OutDir) /
                          ("plate" + std::to_string(Plate++) + ".png"))
                             .string();
      if (Status St = writeImage(Path, S.image()); !St)
        return fail(St.diagnostics());
      printf("%s %s: floor amplitude %g (%s %.3f ms)\n",
             Plate == 2 ? "\nwrote" : "wrote", Path.c_str(), Amplitude,
             frameSourceName(S.lastFrame().Source),
             S.lastFrame().ShadeSeconds * 1e3);
    }
  }
  EngineStats St = E.stats();
  printf("\nspecializations: %u compiled, %u from the disk cache (%s), %u "
         "from memory\n",
         St.Compiles, St.DiskHits,
         E.cacheDir().empty() ? "off" : E.cacheDir().c_str(), St.MemoryHits);
  printf("%s\n", AllVerified
                     ? "every image verified bit for bit against the "
                       "unspecialized shader"
                     : "SOME IMAGES DIFFER from the unspecialized shader");
  return AllVerified ? 0 : 1;
}

} // namespace tool
} // namespace shaderjit
