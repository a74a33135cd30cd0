//===- Session.cpp - The paper's driver loop (Figure 4) -------------------===//
///
/// \file
/// A session holds a G-buffer, each object's shader and values, and the
/// image. For the selected object it keeps its compacted pixel span, the
/// specialization for the selected parameter set and the per-pixel cache:
///
/// 1. selectParams asks the engine for the specialization (on a background
///    thread when asynchronous) and marks the cache stale.
/// 2. Each update reshades the selected object: with the specialization
///    ready, the loader shades it if the cache is stale (new set, or a value
///    outside the set changed), else the reader updates the channels that
///    depend on the set in place; without it, the unspecialized shader
///    shades the object.
/// 3. Measured choice: the engine's cost estimate is a first guess. After
///    the loader, updates take turns between the reader and the
///    unspecialized shader, reader, original, original, reader, until each
///    has run MeasuredRuns times and one is clearly faster, or each has run
///    MaxMeasuredRuns times; from then on the faster (by its mean) shades
///    every update of this selection.
/// 4. The span's colours are scattered into the image.
///
//===----------------------------------------------------------------------===//

#include "shaderjit/Session.h"
#include "shaderjit/Timing.h"

#include <algorithm>
#include <chrono>
#include <future>

namespace shaderjit {

namespace {

/// Runs of the reader and of the unspecialized shader before the choice:
/// at least MeasuredRuns each, and while their means are within
/// ClearMargin of each other, up to MaxMeasuredRuns (two runs of kernels
/// this close pick the slower one too often). Both even, for whole blocks.
constexpr unsigned MeasuredRuns = 2, MaxMeasuredRuns = 6;
constexpr double ClearMargin = 0.1;

/// The reader's and the original's times on the selection, taken in blocks
/// of four: reader, original, original, reader. A shader's cost may move
/// with the slider's value (a texture's footprint, a loop's trip count);
/// over a whole block a steady drift weighs on both alike.
struct Measurement {
  std::vector<double> Reader, Original;
  bool readerNext() const {
    size_t K = (Reader.size() + Original.size()) % 4;
    return K == 0 || K == 3;
  }
  bool done() const {
    size_t Runs = Reader.size();
    if (Runs < MeasuredRuns || Runs != Original.size() || Runs % 2)
      return false;
    double R = mean(Reader), O = mean(Original);
    return Runs >= MaxMeasuredRuns ||
           std::max(R, O) > (1 + ClearMargin) * std::min(R, O);
  }
  static double mean(const std::vector<double> &T) {
    double Sum = 0;
    for (double V : T)
      Sum += V;
    return T.empty() ? 0 : Sum / double(T.size());
  }
  bool originalFaster() const {
    return done() && mean(Original) < mean(Reader);
  }
};
} // namespace

const char *frameSourceName(FrameSource S) {
  switch (S) {
  case FrameSource::Original:
    return "original";
  case FrameSource::Loader:
    return "loader";
  case FrameSource::Reader:
    return "reader";
  case FrameSource::Measuring:
    return "measuring";
  case FrameSource::OriginalFaster:
    return "original-faster";
  }
  return "?";
}

struct Session::Impl {
  Engine &E;
  GBuffer G;
  std::vector<ObjectShading> Objects;
  /// Each object's values when the session began: what reset restores.
  std::vector<std::vector<double>> InitialParams;
  SessionOptions Options;
  Image Img;

  size_t Selected = 0;
  PixelSpan Span;
  std::vector<std::string> Params;
  std::shared_future<Result<std::shared_ptr<const Specialization>>> Pending;
  std::shared_ptr<const Specialization> Spec;
  CacheBuffer Cache;
  /// The selected object's colours, kept across updates so that a frame
  /// neither allocates nor zero-fills them again.
  ColourPlanes Colours;
  bool CacheStale = true;
  Measurement Timing;
  FrameStats Last;

  Impl(Engine &E) : E(E) {}

  Status shadeSelected();
  /// Picks up a finished compile; an error is reported once.
  Status poll(bool Wait);
};

Session::Session(Engine &E, GBuffer G, std::vector<ObjectShading> Objects,
                 SessionOptions Options)
    : P(std::make_unique<Impl>(E)) {
  P->G = std::move(G);
  P->Objects = std::move(Objects);
  for (const ObjectShading &O : P->Objects)
    P->InitialParams.push_back(O.Params);
  P->Options = Options;
  P->Img = Image(P->G.Width, P->G.Height);
  if (!P->Objects.empty())
    P->Span = gatherPixels(P->G, 1);
}

Session::~Session() {
  // A background compile finishes before the session's state goes away.
  if (P->Pending.valid())
    P->Pending.wait();
}

const Image &Session::image() const { return P->Img; }
const GBuffer &Session::gbuffer() const { return P->G; }
const std::vector<ObjectShading> &Session::objects() const {
  return P->Objects;
}
size_t Session::selectedObject() const { return P->Selected; }
const std::vector<std::string> &Session::selectedParams() const {
  return P->Params;
}
const FrameStats &Session::lastFrame() const { return P->Last; }
std::shared_ptr<const Specialization> Session::specialization() const {
  return P->Spec;
}

int Session::objectAt(int I, int J) const {
  if (I < 0 || J < 0 || I >= P->G.Width || J >= P->G.Height)
    return -1;
  uint32_t Id = P->G.ObjectId[size_t(J) * P->G.Width + I];
  return Id == NoObject ? -1 : int(Id - 1);
}

Status Session::renderAll() {
  if (P->Objects.size() != P->G.Objects.size())
    return Diagnostic::error(
        "<session>", "the G-buffer has " + std::to_string(P->G.Objects.size()) +
                         " objects but " + std::to_string(P->Objects.size()) +
                         " are shaded");
  for (size_t K = 0; K < P->Objects.size(); ++K) {
    auto Kernel = P->E.original(*P->Objects[K].Program, P->Options.Kernel);
    if (!Kernel)
      return Kernel.diagnostics();
    PixelSpan Span = gatherPixels(P->G, uint32_t(K + 1));
    ColourPlanes C;
    if (Status Run = (*Kernel)->run(
            Span, makeUniforms(P->G.Objects[K], P->Objects[K].Params), C);
        !Run)
      return Run;
    scatterColours(Span, C, P->G.Width, P->Img.RGB);
  }
  return Ok{};
}

Status Session::selectObject(size_t Index) {
  if (Index >= P->Objects.size())
    return Diagnostic::error(
        "<session>", "no object " + std::to_string(Index) + " (the scene has " +
                         std::to_string(P->Objects.size()) + ")");
  if (P->Pending.valid())
    P->Pending.wait();
  P->Selected = Index;
  P->Span = gatherPixels(P->G, uint32_t(Index + 1));
  P->Colours = ColourPlanes();
  P->Params.clear();
  P->Pending = {};
  P->Spec.reset();
  P->Cache = CacheBuffer();
  P->CacheStale = true;
  P->Timing = {};
  return Ok{};
}

Status Session::selectObject(const std::string &Name) {
  for (size_t K = 0; K < P->Objects.size(); ++K)
    if (P->Objects[K].Name == Name)
      return selectObject(K);
  return Diagnostic::error("<session>", "no object named '" + Name + "'");
}

Status Session::selectParams(const std::vector<std::string> &Params) {
  const Shader &S = *P->Objects[P->Selected].Program;
  for (const std::string &N : Params)
    if (S.findParam(N) < 0)
      return Diagnostic::error(S.fileName(),
                               "shader '" + S.name() +
                                   "' has no control parameter '" + N + "'");
  if (Params.empty())
    return Diagnostic::error(S.fileName(),
                             "select at least one control parameter");
  std::vector<std::string> Sorted = Params;
  std::sort(Sorted.begin(), Sorted.end());
  Sorted.erase(std::unique(Sorted.begin(), Sorted.end()), Sorted.end());
  if (Sorted == P->Params && (P->Spec || P->Pending.valid()))
    return Ok{};
  if (P->Pending.valid())
    P->Pending.wait();
  P->Params = Sorted;
  P->Spec.reset();
  P->CacheStale = true;
  P->Timing = {};
  auto Program = P->Objects[P->Selected].Program;
  SpecializeOptions Opts;
  Opts.Kernel = P->Options.Kernel;
  Engine *E = &P->E;
  auto Work = [E, Program, Sorted, Opts] {
    return E->specialize(*Program, Sorted, Opts);
  };
  if (P->Options.Asynchronous)
    P->Pending = std::async(std::launch::async, Work).share();
  else {
    std::promise<Result<std::shared_ptr<const Specialization>>> Done;
    Done.set_value(Work());
    P->Pending = Done.get_future().share();
  }
  return P->poll(/*Wait=*/false);
}

Status Session::Impl::poll(bool Wait) {
  if (Spec || !Pending.valid())
    return Ok{};
  if (!Wait &&
      Pending.wait_for(std::chrono::seconds(0)) != std::future_status::ready)
    return Ok{};
  auto R = Pending.get();
  Pending = {};
  if (!R)
    return R.diagnostics();
  Result<CacheBuffer> C = (*R)->tryAllocateCache(Span.size());
  if (!C)
    return C.diagnostics();
  Spec = *R;
  Cache = C.take();
  CacheStale = true;
  return Ok{};
}

bool Session::specializationReady() const {
  if (P->Spec)
    return true;
  return P->Pending.valid() && P->Pending.wait_for(std::chrono::seconds(0)) ==
                                   std::future_status::ready;
}

Status Session::waitForSpecialization() { return P->poll(/*Wait=*/true); }

Status Session::Impl::shadeSelected() {
  Status St = poll(/*Wait=*/false);
  if (!St)
    return St;
  const ObjectShading &O = Objects[Selected];
  std::vector<double> U = makeUniforms(G.Objects[Selected], O.Params);
  FrameStats F;
  F.Pixels = Span.size();
  ColourPlanes &C = Colours;
  // A reader that is the unspecialized shader needs no measuring.
  bool Measuring = Spec && !Spec->info().Unspecialized &&
                   !Spec->info().ReaderIsOriginal && !Timing.done();
  Stopwatch T0;
  if (Spec && CacheStale) {
    if (Status Run = Spec->runLoader(Span, U, Cache, C); !Run)
      return Run;
    F.Source = FrameSource::Loader;
    F.LoaderSeconds = F.ShadeSeconds = T0.seconds();
    F.RanLoader = true;
    CacheStale = false;
  } else if (Spec &&
             (Measuring ? Timing.readerNext() : !Timing.originalFaster())) {
    // The reader writes its channels into the loader's planes.
    if (Status Run = Spec->runReader(Span, U, Cache, C); !Run)
      return Run;
    F.Source = FrameSource::Reader;
    F.ShadeSeconds = T0.seconds();
    if (Measuring)
      Timing.Reader.push_back(F.ShadeSeconds);
  } else {
    auto Kernel = E.original(*O.Program, Options.Kernel);
    if (!Kernel)
      return Kernel.diagnostics();
    T0.restart();
    if (Status Run = (*Kernel)->run(Span, U, C); !Run)
      return Run;
    F.ShadeSeconds = T0.seconds();
    if (Spec) {
      // The same colours as the reader's: the loader's planes stay valid.
      F.Source =
          Measuring ? FrameSource::Measuring : FrameSource::OriginalFaster;
      if (Measuring)
        Timing.Original.push_back(F.ShadeSeconds);
    }
  }
  F.Specialized =
      F.Source == FrameSource::Loader || F.Source == FrameSource::Reader;
  if (Spec)
    F.BytesPerPixel = Spec->info().BytesPerPixel;
  F.Chosen = Spec && F.Source != FrameSource::Loader && !Measuring;
  F.ReaderSeconds = Measurement::mean(Timing.Reader);
  F.OriginalSeconds = Measurement::mean(Timing.Original);
  scatterColours(Span, C, G.Width, Img.RGB);
  Last = F;
  return Ok{};
}

Status
Session::setValues(const std::vector<std::pair<std::string, double>> &Values) {
  ObjectShading &O = P->Objects[P->Selected];
  std::vector<double> New = O.Params;
  bool OutsideSet = false;
  for (const auto &[Name, V] : Values) {
    int K = O.Program->findParam(Name);
    if (K < 0)
      return Diagnostic::error(O.Program->fileName(),
                               "shader '" + O.Program->name() +
                                   "' has no control parameter '" + Name + "'");
    New[K] = V;
    if (New[K] != O.Params[K] &&
        std::find(P->Params.begin(), P->Params.end(), Name) == P->Params.end())
      OutsideSet = true;
  }
  Status Valid = checkParamValues(*O.Program, New);
  if (!Valid)
    return Valid;
  O.Params = New;
  if (OutsideSet)
    P->CacheStale = true;
  return P->shadeSelected();
}

Status Session::setValue(const std::string &Param, double Value) {
  return setValues({{Param, Value}});
}

Status Session::resetValues() {
  P->Objects[P->Selected].Params = P->InitialParams[P->Selected];
  P->CacheStale = true;
  return P->shadeSelected();
}

Status Session::reshade() { return P->shadeSelected(); }

} // namespace shaderjit
