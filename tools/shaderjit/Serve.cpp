//===- Serve.cpp - shaderjit serve: the driver loop as a web page ---------===//
///
/// \file
/// `shaderjit serve` runs the paper's driver loop (section 2.3, Figure 4)
/// behind a small HTTP server (cpp-httplib) and serves a page that drives it
/// (tools/shaderjit/web, embedded at build time by cmake/EmbedWeb.cmake):
/// click an object, grab a slider (the object's shader is specialized on the
/// parameter and the loader runs once), drag (the reader reshades), read the
/// timings. docs/viewer.md describes the protocol and the design:
///
///  1. Sessions: each browser tab creates a viewer session (a G-buffer at
///     the tab's resolution and a shaderjit::Session over it); requests name
///     it. At most MaxSessions live; creating one more evicts the least
///     recently used, whose tab transparently creates a new one. Each
///     session has a mutex, so requests on one session run one at a time;
///     the page keeps at most one request in flight and coalesces the rest
///     (newest value wins). All sessions share one Engine.
///  2. Frames: an update answers with a binary frame, a little-endian u32
///     header length, a JSON header (rectangle, stats) and the RGBA8 pixels
///     of the changed object's bounding rectangle. Pixels are the linear
///     image encoded to 8-bit sRGB exactly as writeImage encodes a PNG
///     (SRGBEncoder, the table form of encodeSRGB), so the page shows what
///     `shaderjit render` writes.
///  3. Safety: only the embedded files are served; shader files are
///     confined to one folder (plain names, no `..`, no absolute paths, no
///     symlink escaping it); bodies are capped; every malformed request
///     gets a 4xx answer with a JSON error; POSTs must be JSON (a
///     cross-site form cannot send one without a CORS preflight, which is
///     never granted) and, on a loopback bind, the Host header must name
///     the loopback (no DNS rebinding).
///
//===----------------------------------------------------------------------===//

#include "Commands.h"

#include "shaderjit/Engine.h"
#include "shaderjit/Image.h"
#include "shaderjit/InputFile.h"
#include "shaderjit/Scene.h"
#include "shaderjit/Session.h"
#include "shaderjit/Shader.h"

#include <httplib.h>
#include <nlohmann/json.hpp>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cctype>
#include <csignal>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <mutex>
#include <random>
#include <sstream>

namespace shaderjit {
namespace tool {

namespace {

#include "ViewerWeb.inc"

using json = nlohmann::json;
using Clock = std::chrono::steady_clock;
namespace fs = std::filesystem;

double msSince(Clock::time_point T0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - T0).count();
}

//===----------------------------------------------------------------------===//
// 8-bit sRGB, exactly as writeImage writes a PNG
//===----------------------------------------------------------------------===//

/// Encodes the pixels Indices[Begin, End) of Img as RGB (3 bytes each) at
/// Out + 3 * Begin.
void encodeRGB(const Image &Img, const std::vector<uint32_t> &Indices,
               size_t Begin, size_t End, uint8_t *Out) {
  const SRGBEncoder &Enc = SRGBEncoder::get();
  for (size_t K = Begin; K != End; ++K) {
    const float *Px = &Img.RGB[size_t(Indices[K]) * 3];
    uint8_t *O = Out + K * 3;
    O[0] = Enc(Px[0]);
    O[1] = Enc(Px[1]);
    O[2] = Enc(Px[2]);
  }
}

/// Encodes the whole image as opaque RGBA (4 bytes a pixel).
void encodeRGBA(const Image &Img, char *Out) {
  const SRGBEncoder &Enc = SRGBEncoder::get();
  size_t N = size_t(Img.Width) * Img.Height;
  tbb::parallel_for(tbb::blocked_range<size_t>(0, N, 32768),
                    [&](const tbb::blocked_range<size_t> &R) {
                      for (size_t K = R.begin(); K != R.end(); ++K) {
                        const float *Px = &Img.RGB[K * 3];
                        uint32_t P = uint32_t(Enc(Px[0])) |
                                     uint32_t(Enc(Px[1])) << 8 |
                                     uint32_t(Enc(Px[2])) << 16 | 0xFF000000u;
                        std::memcpy(Out + K * 4, &P, 4); // little-endian
                      }
                    });
}

//===----------------------------------------------------------------------===//
// Errors and request parsing
//===----------------------------------------------------------------------===//

/// Thrown by handlers; answered as {"error": Message, "diagnostics": [...]}.
struct HttpError {
  int Code;
  std::string Message;
  std::vector<std::string> Diagnostics;
};

[[noreturn]] void raise(int Code, std::string Message,
                        std::vector<std::string> Diagnostics = {}) {
  throw HttpError{Code, std::move(Message), std::move(Diagnostics)};
}

std::vector<std::string> diagnosticLines(const std::vector<Diagnostic> &D) {
  std::vector<std::string> Lines;
  for (const Diagnostic &X : D)
    Lines.push_back(X.str());
  return Lines;
}

/// A short, printable excerpt of untrusted text for error messages.
std::string quote(const std::string &S) {
  std::string Out;
  for (char C : S.substr(0, 64))
    Out += (C >= 0x20 && C < 0x7F) ? C : '?';
  return "'" + Out + (S.size() > 64 ? "...'" : "'");
}

constexpr size_t MaxBody = 64 * 1024;
constexpr int MaxNesting = 16;
constexpr int MaxSide = 4096;
constexpr size_t MaxViewerPixels = size_t(3840) * 2160;

json parseBody(const httplib::Request &Q) {
  // Deeply nested input is refused before the parser sees it.
  int Depth = 0;
  bool InString = false, Escape = false;
  for (char C : Q.body) {
    if (InString) {
      if (Escape)
        Escape = false;
      else if (C == '\\')
        Escape = true;
      else if (C == '"')
        InString = false;
    } else if (C == '"') {
      InString = true;
    } else if (C == '[' || C == '{') {
      if (++Depth > MaxNesting)
        raise(400, "the body nests deeper than " + std::to_string(MaxNesting));
    } else if (C == ']' || C == '}') {
      --Depth;
    }
  }
  json J = json::parse(Q.body, nullptr, /*allow_exceptions=*/false);
  if (J.is_discarded())
    raise(400, "the body is not valid JSON");
  if (!J.is_object())
    raise(400, "the body must be a JSON object");
  return J;
}

std::string getString(const json &J, const char *Key, size_t MaxLength) {
  auto It = J.find(Key);
  if (It == J.end() || !It->is_string())
    raise(400, std::string("\"") + Key + "\" must be a string");
  const std::string &S = It->get_ref<const std::string &>();
  if (S.empty() || S.size() > MaxLength)
    raise(400, std::string("\"") + Key + "\" must have 1 to " +
                   std::to_string(MaxLength) + " characters");
  return S;
}

long long getInteger(const json &J, const char *Key, long long Lo,
                     long long Hi) {
  auto It = J.find(Key);
  if (It == J.end() || !It->is_number())
    raise(400, std::string("\"") + Key + "\" must be a number");
  double D = It->get<double>();
  if (!(D >= double(Lo) && D <= double(Hi)) || D != std::floor(D))
    raise(400, std::string("\"") + Key + "\" must be an integer in [" +
                   std::to_string(Lo) + ", " + std::to_string(Hi) + "]");
  return (long long)D;
}

void checkSize(long long W, long long H) {
  if (size_t(W) * size_t(H) > MaxViewerPixels)
    raise(400, "the viewer's largest image is 3840x2160 pixels; " +
                   std::to_string(W) + "x" + std::to_string(H) + " is more");
}

//===----------------------------------------------------------------------===//
// Shaders: the shipped ones and the *.c files of one folder
//===----------------------------------------------------------------------===//

class ShaderCatalog {
public:
  explicit ShaderCatalog(std::string Folder) {
    std::error_code EC;
    if (!Folder.empty())
      Root = fs::canonical(Folder, EC);
    if (EC)
      Root.clear();
  }
  const fs::path &folder() const { return Root; }

  /// Choices as {id, label}: "shipped:NAME", then "file:NAME.c".
  json list() const {
    json Out = json::array();
    for (const std::string &N : Shader::shippedNames())
      Out.push_back({{"id", "shipped:" + N}, {"label", N + " (shipped)"}});
    std::vector<std::string> Files;
    std::error_code EC;
    if (!Root.empty())
      for (fs::directory_iterator It(Root, EC), End; !EC && It != End;
           It.increment(EC)) {
        std::string Name = It->path().filename().string();
        if (Name.size() > 2 && Name.compare(Name.size() - 2, 2, ".c") == 0 &&
            validName(Name).empty() && !resolve(Name).empty())
          Files.push_back(Name);
        if (Files.size() >= 1000)
          break;
      }
    std::sort(Files.begin(), Files.end());
    for (const std::string &N : Files)
      Out.push_back({{"id", "file:" + N}, {"label", N}});
    return Out;
  }

  /// Compiles the shader an id names; on bad input an HttpError, on a
  /// shader that does not compile the diagnostics.
  Result<std::shared_ptr<const Shader>> load(const std::string &Id,
                                             std::string &Label) const {
    if (Id.rfind("shipped:", 0) == 0) {
      std::string Name = Id.substr(8);
      auto Src = Shader::shippedSource(Name);
      if (!Src)
        raise(404, "no shipped shader named " + quote(Name));
      Label = Name + " (shipped)";
      return Shader::compileSource(*Src, Name + ".c");
    }
    if (Id.rfind("file:", 0) != 0)
      raise(400, "a shader id is \"shipped:NAME\" or \"file:NAME.c\", not " +
                     quote(Id));
    std::string Name = Id.substr(5);
    std::string Why = validName(Name);
    if (!Why.empty())
      raise(400, "shader " + quote(Name) + ": " + Why);
    if (Root.empty())
      raise(404, "no shader folder: the scene is the built-in one; start "
                 "`shaderjit serve` with --shaders DIR to open files");
    fs::path P = resolve(Name);
    if (P.empty()) {
      std::error_code EC;
      if (fs::exists(fs::symlink_status(Root / Name, EC)))
        raise(403, "shader " + quote(Name) +
                       " is not a regular file inside the shader folder");
      raise(404, "no shader " + quote(Name) + " in the shader folder");
    }
    std::error_code EC;
    if (fs::file_size(P, EC) > MaxShaderSourceBytes)
      raise(413, "shader " + quote(Name) + " is larger than 1 MiB");
    auto Text = readInputFile(P.string(), "shader file", MaxShaderSourceBytes);
    if (!Text)
      raise(500, "cannot read shader " + quote(Name));
    Label = Name;
    return Shader::compileSource(*Text, Name);
  }

private:
  fs::path Root;

  /// Empty when Name is a plain file name ending in .c; else why not.
  static std::string validName(const std::string &Name) {
    if (Name.empty() || Name.size() > 255)
      return "a file name has 1 to 255 characters";
    if (Name[0] == '/')
      return "absolute paths are not allowed";
    if (Name.find("..") != std::string::npos)
      return "'..' is not allowed";
    for (char C : Name)
      if (!(std::isalnum((unsigned char)C) || C == '_' || C == '-' ||
            C == '.' || C == '+'))
        return C == '/' || C == '\\'
                   ? "only files directly in the shader folder can be opened"
                   : "a file name may hold letters, digits and _ - . + only";
    if (Name[0] == '.')
      return "hidden files are not shaders";
    if (Name.size() < 3 || Name.compare(Name.size() - 2, 2, ".c") != 0)
      return "a shader file name ends in .c";
    return "";
  }
  /// The canonical path of Root/Name when it is a regular file whose real
  /// location is directly in Root (a symlink may not lead out); else empty.
  fs::path resolve(const std::string &Name) const {
    std::error_code EC;
    fs::path P = fs::canonical(Root / Name, EC);
    if (EC || P.parent_path() != Root || !fs::is_regular_file(P, EC) || EC)
      return {};
    return P;
  }
};

//===----------------------------------------------------------------------===//
// Viewer sessions
//===----------------------------------------------------------------------===//

struct Rect {
  int X = 0, Y = 0, W = 0, H = 0;
};

/// An object's shader as the page names it: the id the shader list uses
/// (empty when it is not in the list) and a label.
struct ShaderRef {
  std::string Id, Label;
};

/// What a frame carries (see Viewer::sendFrame).
enum class Pixels { None, Object, Whole };

/// One tab's state: a shaderjit::Session and what the page needs besides.
struct ViewerSession {
  std::mutex M; ///< held for every request on the session
  std::string Id;
  std::unique_ptr<Session> S;
  /// What resetValues restores (the scene's values; a newly opened
  /// shader's defaults), and each object's shader label.
  std::vector<ObjectShading> Initial;
  std::vector<ShaderRef> Labels;
  int Selected = -1;
  std::vector<uint32_t> SelPixels;
  Rect SelRect;
  /// The unspecialized shader's time on the selected object, measured on
  /// selection and on every frame it shades.
  double OriginalMs = 0;
  /// The parameter set whose reader shaded the last frame (empty: the
  /// unspecialized shader did).
  std::vector<std::string> FrameParams;
  /// The object pixels (RGB8) of the last frame sent, and its seq: what a
  /// delta frame is relative to.
  std::vector<uint8_t> Sent, Scratch;
  uint64_t SentSeq = 0;
  bool SpecFailed = false;
  std::vector<std::string> SpecDiagnostics;
  uint64_t Updates = 0;
};

class Viewer {
public:
  Viewer(Scene Sc, std::vector<ObjectShading> Shading, std::string SceneName,
         std::string ShaderFolder, int Width, int Height, size_t MaxSessions)
      : Sc(std::move(Sc)), Shading(std::move(Shading)),
        SceneName(std::move(SceneName)), Catalog(std::move(ShaderFolder)),
        DefaultW(Width), DefaultH(Height), MaxSessions(MaxSessions) {
    for (const SceneObject &O : this->Sc.Objects)
      SceneLabels.push_back(sceneRef(O.Shader));
    SRGBEncoder::get(); // builds the table now rather than in the first frame
  }

  void install(httplib::Server &Svr, bool LoopbackOnly);

private:
  Scene Sc;
  std::vector<ObjectShading> Shading;
  std::vector<ShaderRef> SceneLabels;
  std::string SceneName;
  ShaderCatalog Catalog;
  int DefaultW, DefaultH;
  size_t MaxSessions;
  Engine E; ///< declared before the sessions, so it outlives them

  /// The scene's reference to a shader: a shipped name, or a file that may
  /// be in the shader folder.
  ShaderRef sceneRef(const std::string &Ref) const {
    if (Shader::shippedSource(Ref))
      return {"shipped:" + Ref, Ref + " (shipped)"};
    fs::path P(Ref);
    if (P.is_relative() && !Sc.Folder.empty())
      P = fs::path(Sc.Folder) / P;
    std::error_code EC;
    fs::path C = fs::canonical(P, EC);
    if (!EC && !Catalog.folder().empty() && C.parent_path() == Catalog.folder())
      return {"file:" + C.filename().string(), C.filename().string()};
    return {"", Ref};
  }

  std::mutex TableMutex;
  std::map<std::string, std::pair<uint64_t, std::shared_ptr<ViewerSession>>>
      Sessions; ///< id -> (last use, session)
  uint64_t UseClock = 0;
  std::mutex CreateMutex; ///< one G-buffer render at a time
  std::mt19937_64 Random{std::random_device{}()};

  std::shared_ptr<ViewerSession> find(const json &Body);
  std::shared_ptr<ViewerSession> create(int W, int H);

  void rebuild(ViewerSession &V, GBuffer G, std::vector<ObjectShading> Init,
               const std::vector<std::vector<double>> &Current,
               std::vector<ShaderRef> Labels, int Select,
               const std::vector<std::string> &Params);
  void select(ViewerSession &V, int K);
  json state(const ViewerSession &V) const;
  json describeObject(const ViewerSession &V, size_t K) const;
  json frameHeader(const ViewerSession &V) const;
  void sendFrame(ViewerSession &V, json Header, Pixels What, uint64_t Have,
                 Clock::time_point Start, httplib::Response &Res);
  /// Numbers the object frames sent, across sessions.
  std::atomic<uint64_t> SeqClock{0};
  /// A parameter set is selected and its compile has not finished.
  static bool compiling(const ViewerSession &V) {
    return !V.S->selectedParams().empty() && !V.S->specializationReady();
  }
  /// Records what shaded the frame just shaded.
  void shaded(ViewerSession &V) {
    ++V.Updates;
    const FrameStats &F = V.S->lastFrame();
    if (F.Specialized)
      V.FrameParams = V.S->selectedParams();
    else {
      V.FrameParams.clear();
      V.OriginalMs = F.ShadeSeconds * 1e3;
    }
  }
  size_t selectedIndex(const ViewerSession &V) const {
    if (V.Selected < 0)
      raise(409, "select an object first");
    return size_t(V.Selected);
  }

  void handleSession(const json &B, httplib::Response &Res);
  void handleState(const json &B, httplib::Response &Res);
  void handleFrame(const json &B, httplib::Response &Res);
  void handleIds(const json &B, httplib::Response &Res);
  void handleSelect(const json &B, httplib::Response &Res);
  void handleUpdate(const json &B, httplib::Response &Res);
  void handleReset(const json &B, httplib::Response &Res);
  void handleResize(const json &B, httplib::Response &Res);
  void handleShader(const json &B, httplib::Response &Res);
};

std::shared_ptr<ViewerSession> Viewer::find(const json &Body) {
  std::string Id = getString(Body, "session", 64);
  std::lock_guard<std::mutex> L(TableMutex);
  auto It = Sessions.find(Id);
  if (It == Sessions.end())
    raise(404, "unknown session " + quote(Id) +
                   " (expired or never created); POST /api/session makes one");
  It->second.first = ++UseClock;
  return It->second.second;
}

std::shared_ptr<ViewerSession> Viewer::create(int W, int H) {
  auto V = std::make_shared<ViewerSession>();
  {
    std::lock_guard<std::mutex> L(CreateMutex);
    auto G = renderGBuffer(Sc, W, H);
    if (!G)
      raise(400, "cannot render the G-buffer", diagnosticLines(G.diagnostics()));
    rebuild(*V, G.take(), Shading, {}, SceneLabels, -1, {});
  }
  std::shared_ptr<ViewerSession> Evicted;
  std::lock_guard<std::mutex> L(TableMutex);
  char Buf[33];
  snprintf(Buf, sizeof(Buf), "%016llx%016llx", (unsigned long long)Random(),
           (unsigned long long)Random());
  V->Id = Buf;
  if (Sessions.size() >= MaxSessions) {
    auto Oldest = std::min_element(
        Sessions.begin(), Sessions.end(), [](const auto &A, const auto &B) {
          return A.second.first < B.second.first;
        });
    Evicted = std::move(Oldest->second.second);
    Sessions.erase(Oldest);
  }
  Sessions[V->Id] = {++UseClock, V};
  return V;
  // Evicted (if any) is destroyed after the table's lock is released.
}

/// Replaces V's session by one over G shaded by Init, then restores the
/// Current values (objects whose list is empty keep Init's), the selection
/// and the parameter set.
void Viewer::rebuild(ViewerSession &V, GBuffer G,
                     std::vector<ObjectShading> Init,
                     const std::vector<std::vector<double>> &Current,
                     std::vector<ShaderRef> Labels, int Select,
                     const std::vector<std::string> &Params) {
  auto S = std::make_unique<Session>(E, std::move(G), Init);
  Status St = S->renderAll();
  if (!St)
    raise(500, "cannot shade the scene", diagnosticLines(St.diagnostics()));
  for (size_t K = 0; K < Current.size() && K < Init.size(); ++K) {
    if (Current[K].empty() || Current[K] == Init[K].Params)
      continue;
    std::vector<std::pair<std::string, double>> Named;
    const auto &Ps = Init[K].Program->params();
    for (size_t I = 0; I < Ps.size() && I < Current[K].size(); ++I)
      Named.push_back({Ps[I].Name, Current[K][I]});
    Status A = S->selectObject(K);
    if (A)
      A = S->setValues(Named);
    if (!A)
      raise(500, "cannot restore the values of '" + Init[K].Name + "'",
            diagnosticLines(A.diagnostics()));
  }
  V.S = std::move(S);
  V.Initial = std::move(Init);
  V.Labels = std::move(Labels);
  V.Selected = -1;
  V.SelPixels.clear();
  V.SelRect = {};
  if (Select >= 0) {
    select(V, Select);
    if (!Params.empty()) {
      Status P = V.S->selectParams(Params);
      if (!P)
        raise(500, "cannot specialize", diagnosticLines(P.diagnostics()));
    }
  }
}

/// Selects object K: its pixels and bounding rectangle, and one frame of
/// the unspecialized shader to time it (the image does not change).
void Viewer::select(ViewerSession &V, int K) {
  Status St = V.S->selectObject(size_t(K));
  if (!St)
    raise(404, St.diagnostics().empty() ? "no such object"
                                        : St.diagnostics()[0].Message);
  V.Selected = K;
  V.Sent.clear();
  V.SentSeq = 0;
  V.SpecFailed = false;
  V.SpecDiagnostics.clear();
  const GBuffer &G = V.S->gbuffer();
  V.SelPixels.clear();
  int X0 = G.Width, Y0 = G.Height, X1 = -1, Y1 = -1;
  for (int J = 0; J < G.Height; ++J)
    for (int I = 0; I < G.Width; ++I) {
      uint32_t Idx = uint32_t(J) * G.Width + I;
      if (G.ObjectId[Idx] != uint32_t(K + 1))
        continue;
      V.SelPixels.push_back(Idx);
      X0 = std::min(X0, I), X1 = std::max(X1, I);
      Y0 = std::min(Y0, J), Y1 = std::max(Y1, J);
    }
  V.SelRect = X1 < 0 ? Rect{} : Rect{X0, Y0, X1 - X0 + 1, Y1 - Y0 + 1};
  St = V.S->reshade();
  if (!St)
    raise(500, "cannot shade '" + V.S->objects()[K].Name + "'",
          diagnosticLines(St.diagnostics()));
  V.OriginalMs = V.S->lastFrame().ShadeSeconds * 1e3;
  V.FrameParams.clear();
}

json Viewer::describeObject(const ViewerSession &V, size_t K) const {
  const ObjectShading &O = V.S->objects()[K];
  json Params = json::array();
  for (const ParamInfo &P : O.Program->params()) {
    bool Int = P.Type == ParamInfo::Kind::Int;
    // Without a declared range the slider spans the default +- 1, as
    // `shaderjit demo` does.
    Params.push_back({{"name", P.Name},
                      {"type", Int ? "int" : "double"},
                      {"default", P.Default},
                      {"min", P.HasRange ? P.Min : P.Default - 1},
                      {"max", P.HasRange ? P.Max : P.Default + 1},
                      {"hasRange", P.HasRange}});
  }
  return {{"index", K},
          {"name", O.Name},
          {"shader", V.Labels[K].Label},
          {"shaderId", V.Labels[K].Id},
          {"function", O.Program->name()},
          {"params", Params},
          {"values", O.Params},
          {"initial", V.Initial[K].Params}};
}

json Viewer::state(const ViewerSession &V) const {
  const GBuffer &G = V.S->gbuffer();
  json Objects = json::array();
  for (size_t K = 0; K < V.S->objects().size(); ++K)
    Objects.push_back(describeObject(V, K));
  return {{"session", V.Id},
          {"scene", SceneName},
          {"width", G.Width},
          {"height", G.Height},
          {"objects", Objects},
          {"selected", V.Selected < 0 ? json(nullptr) : json(V.Selected)},
          {"params", V.Selected < 0 ? json::array()
                                    : json(V.S->selectedParams())},
          {"compiling", V.Selected >= 0 && compiling(V)},
          {"originalMs", V.OriginalMs},
          {"shaders", Catalog.list()},
          {"shaderFolder", Catalog.folder().empty() ? json(nullptr)
                                                    : json(Catalog.folder()
                                                               .filename()
                                                               .string())},
          {"maxSessions", MaxSessions}};
}

json Viewer::frameHeader(const ViewerSession &V) const {
  const FrameStats &F = V.S->lastFrame();
  double ShadeMs = F.ShadeSeconds * 1e3;
  json H = {{"object", V.Selected},
            {"values", V.Selected < 0
                           ? json::array()
                           : json(V.S->objects()[V.Selected].Params)},
            {"params", V.S->selectedParams()},
            {"compiling", compiling(V)},
            {"specialized", F.Specialized},
            {"frameParams", V.FrameParams},
            {"ranLoader", F.RanLoader},
            {"loaderMs", F.LoaderSeconds * 1e3},
            {"shadeMs", ShadeMs},
            {"originalMs", V.OriginalMs},
            {"ratio", F.Specialized && ShadeMs > 0 ? json(V.OriginalMs / ShadeMs)
                                                   : json(nullptr)},
            {"bytesPerPixel", F.BytesPerPixel},
            {"pixels", F.Pixels},
            {"update", V.Updates}};
  if (auto Spec = V.S->specialization())
    if (Spec->info().Unspecialized)
      H["unspecializedReason"] = Spec->info().Reason;
  if (V.SpecFailed)
    H["diagnostics"] = V.SpecDiagnostics;
  return H;
}

/// Answers a binary frame: a u32 (little-endian) header length N, the
/// pixels in 8-bit sRGB, then the N bytes of the JSON header (last, so that
/// its serverMs includes the encoding). The pixels are
///  - Whole: the whole image as RGBA, row by row ("rgba8");
///  - Object: the selected object's pixels in scan order as RGB, placed by
///    the page from the id mask ("rgb8-object"; x, y, w, h is their
///    bounding rectangle); or, when the page says it holds frame `seq` of
///    the object (Have) and it is the last one sent, only what changed
///    since ("rgb8-delta": a bit per object pixel, then the RGB of the
///    pixels whose bit is set);
///  - None: nothing (a frame that only reports the state).
void Viewer::sendFrame(ViewerSession &V, json Header, Pixels What,
                       uint64_t Have, Clock::time_point Start,
                       httplib::Response &Res) {
  const GBuffer &G = V.S->gbuffer();
  Rect R = What == Pixels::Whole    ? Rect{0, 0, G.Width, G.Height}
           : What == Pixels::Object ? V.SelRect
                                    : Rect{};
  std::string Body(4, '\0');
  const char *Format = What == Pixels::Whole ? "rgba8" : "rgb8-object";
  size_t Count = 0;
  if (What == Pixels::Whole) {
    Count = G.pixelCount();
    Body.resize(4 + Count * 4);
    encodeRGBA(V.S->image(), &Body[4]);
  } else if (What == Pixels::Object) {
    Count = V.SelPixels.size();
    std::vector<uint8_t> &Now = V.Scratch;
    Now.resize(Count * 3);
    size_t Changed = Count;
    bool Delta = Have != 0 && Have == V.SentSeq && V.Sent.size() == Now.size();
    if (Delta) {
      // One pass encodes, compares with the last frame sent and sets the
      // mask bits, in chunks of 8 * 4096 pixels (each owns its mask bytes)
      // that count their changed pixels; a second places those.
      constexpr size_t Chunk = 8 * 4096;
      size_t Chunks = (Count + Chunk - 1) / Chunk, MaskBytes = (Count + 7) / 8;
      std::vector<size_t> Counts(Chunks + 1, 0);
      Body.reserve(4 + MaskBytes + Count * 3 + 4096);
      Body.resize(4 + MaskBytes);
      uint8_t *Mask = reinterpret_cast<uint8_t *>(&Body[4]);
      tbb::parallel_for(size_t(0), Chunks, [&](size_t C) {
        size_t Begin = C * Chunk, End = std::min(Count, Begin + Chunk), N = 0;
        encodeRGB(V.S->image(), V.SelPixels, Begin, End, Now.data());
        for (size_t K = Begin; K < End; ++K) {
          const uint8_t *A = &Now[K * 3], *B = &V.Sent[K * 3];
          if ((A[0] ^ B[0]) | (A[1] ^ B[1]) | (A[2] ^ B[2])) {
            Mask[K >> 3] = uint8_t(Mask[K >> 3] | (1u << (K & 7)));
            ++N;
          }
        }
        Counts[C + 1] = N;
      });
      for (size_t C = 0; C < Chunks; ++C)
        Counts[C + 1] += Counts[C];
      Changed = Counts[Chunks];
      // Worth it unless most pixels changed.
      Delta = MaskBytes + Changed * 3 < Count * 3 * 9 / 10;
      if (Delta) {
        Body.resize(4 + MaskBytes + Changed * 3);
        Mask = reinterpret_cast<uint8_t *>(&Body[4]);
        char *Pix = &Body[4 + MaskBytes];
        tbb::parallel_for(size_t(0), Chunks, [&](size_t C) {
          char *Out = Pix + Counts[C] * 3;
          for (size_t K = C * Chunk, E = std::min(Count, K + Chunk); K < E;
               ++K)
            if (Mask[K >> 3] & (1u << (K & 7))) {
              std::memcpy(Out, &Now[K * 3], 3);
              Out += 3;
            }
        });
        Format = "rgb8-delta";
        Header["base"] = V.SentSeq;
      } else {
        Body.resize(4);
        Changed = Count;
      }
    } else {
      tbb::parallel_for(
          tbb::blocked_range<size_t>(0, Count, 32768),
          [&](const tbb::blocked_range<size_t> &B) {
            encodeRGB(V.S->image(), V.SelPixels, B.begin(), B.end(),
                              Now.data());
          });
    }
    if (!Delta) {
      Body.reserve(4 + Now.size() + 4096);
      Body.append(reinterpret_cast<const char *>(Now.data()), Now.size());
    }
    Header["changed"] = Changed;
    std::swap(V.Sent, Now);
    Header["seq"] = V.SentSeq = ++SeqClock;
  }
  Header["x"] = R.X;
  Header["y"] = R.Y;
  Header["w"] = R.W;
  Header["h"] = R.H;
  Header["width"] = G.Width;
  Header["height"] = G.Height;
  Header["format"] = Format;
  Header["count"] = Count;
  Header["serverMs"] = msSince(Start);
  std::string H = Header.dump();
  uint32_t N = uint32_t(H.size());
  for (int K = 0; K < 4; ++K)
    Body[K] = char((N >> (8 * K)) & 0xFF);
  Body += H;
  Res.set_header("Cache-Control", "no-store");
  Res.body = std::move(Body);
  Res.set_header("Content-Type", "application/octet-stream");
}

/// The optional "have" of an update or reset: the seq of the last frame of
/// the object the page applied (0: none).
uint64_t haveSeq(const json &B) {
  auto It = B.find("have");
  if (It == B.end() || It->is_null())
    return 0;
  if (!It->is_number_unsigned())
    raise(400, "\"have\" must be a frame's seq (a non-negative integer)");
  return It->get<uint64_t>();
}

//===----------------------------------------------------------------------===//
// Handlers
//===----------------------------------------------------------------------===//

void sendJson(httplib::Response &Res, const json &J, int Code = 200) {
  Res.status = Code;
  Res.set_header("Cache-Control", "no-store");
  Res.set_content(J.dump(), "application/json");
}

void Viewer::handleSession(const json &B, httplib::Response &Res) {
  // A tab that reloads keeps its session while it lives.
  if (auto It = B.find("session"); It != B.end() && It->is_string()) {
    std::shared_ptr<ViewerSession> V;
    {
      std::lock_guard<std::mutex> L(TableMutex);
      auto S = Sessions.find(It->get<std::string>());
      if (S != Sessions.end()) {
        S->second.first = ++UseClock;
        V = S->second.second;
      }
    }
    if (V) {
      std::lock_guard<std::mutex> L(V->M);
      return sendJson(Res, state(*V));
    }
  }
  int W = DefaultW, H = DefaultH;
  if (B.contains("width") || B.contains("height")) {
    W = int(getInteger(B, "width", 1, MaxSide));
    H = int(getInteger(B, "height", 1, MaxSide));
    checkSize(W, H);
  }
  auto V = create(W, H);
  std::lock_guard<std::mutex> L(V->M);
  sendJson(Res, state(*V));
}

void Viewer::handleState(const json &B, httplib::Response &Res) {
  auto V = find(B);
  std::lock_guard<std::mutex> L(V->M);
  sendJson(Res, state(*V));
}

void Viewer::handleFrame(const json &B, httplib::Response &Res) {
  auto T0 = Clock::now();
  auto V = find(B);
  std::lock_guard<std::mutex> L(V->M);
  sendFrame(*V, frameHeader(*V), Pixels::Whole, 0, T0, Res);
}

/// The object id of every pixel (0: none, k: object k-1), one byte a pixel
/// for up to 255 objects, else two (little-endian), laid out as a frame (u32
/// header length, ids, JSON header): the page draws the selected object's
/// outline from it and places "rgb8-object" pixels with it.
void Viewer::handleIds(const json &B, httplib::Response &Res) {
  auto V = find(B);
  std::lock_guard<std::mutex> L(V->M);
  const GBuffer &G = V->S->gbuffer();
  unsigned Bytes = G.Objects.size() < 256 ? 1 : 2;
  std::string H = json{{"width", G.Width}, {"height", G.Height},
                       {"bytes", Bytes}}.dump();
  std::string Body(4 + G.pixelCount() * Bytes, '\0');
  uint32_t N = uint32_t(H.size());
  for (int K = 0; K < 4; ++K)
    Body[K] = char((N >> (8 * K)) & 0xFF);
  char *Out = &Body[4];
  for (size_t K = 0; K < G.pixelCount(); ++K) {
    uint32_t Id = std::min<uint32_t>(G.ObjectId[K], 65535);
    Out[K * Bytes] = char(Id & 0xFF);
    if (Bytes == 2)
      Out[K * 2 + 1] = char(Id >> 8);
  }
  Body += H;
  Res.set_header("Cache-Control", "no-store");
  Res.body = std::move(Body);
  Res.set_header("Content-Type", "application/octet-stream");
}

void Viewer::handleSelect(const json &B, httplib::Response &Res) {
  auto V = find(B);
  std::lock_guard<std::mutex> L(V->M);
  int K = -1;
  if (B.contains("object")) {
    const json &O = B["object"];
    if (O.is_string()) {
      const std::string &Name = O.get_ref<const std::string &>();
      for (size_t I = 0; I < V->S->objects().size(); ++I)
        if (V->S->objects()[I].Name == Name)
          K = int(I);
      if (K < 0)
        raise(404, "no object named " + quote(Name));
    } else {
      K = int(getInteger(B, "object", 0, 1 << 30));
      if (size_t(K) >= V->S->objects().size())
        raise(404, "no object " + std::to_string(K) + " (the scene has " +
                       std::to_string(V->S->objects().size()) + ")");
    }
  } else {
    const GBuffer &G = V->S->gbuffer();
    int X = int(getInteger(B, "x", 0, G.Width - 1));
    int Y = int(getInteger(B, "y", 0, G.Height - 1));
    K = V->S->objectAt(X, Y);
    if (K < 0) {
      // A click on the background deselects.
      V->Selected = -1;
      return sendJson(Res, state(*V));
    }
  }
  select(*V, K);
  sendJson(Res, state(*V));
}

/// {session, params?: [names], values?: {name: number}, reshade?: bool}:
/// switches the parameter set when it differs (Session::selectParams; the
/// compile runs in the background), sets the values (the reader, or the
/// unspecialized shader while compiling, reshades the object) and answers
/// the object's rectangle; with neither values nor reshade, a frame with an
/// empty rectangle that only reports the state.
void Viewer::handleUpdate(const json &B, httplib::Response &Res) {
  auto T0 = Clock::now();
  uint64_t Have = haveSeq(B);
  auto V = find(B);
  std::lock_guard<std::mutex> L(V->M);
  size_t K = selectedIndex(*V);
  const ObjectShading &O = V->S->objects()[K];
  const Shader &Sh = *O.Program;

  if (B.contains("params")) {
    const json &P = B["params"];
    if (!P.is_array() || P.empty() || P.size() > 64)
      raise(400, "\"params\" must be a list of 1 to 64 parameter names");
    std::vector<std::string> Names;
    for (const json &N : P) {
      if (!N.is_string())
        raise(400, "\"params\" must hold strings");
      if (Sh.findParam(N.get<std::string>()) < 0)
        raise(404, "shader '" + Sh.name() + "' has no control parameter " +
                       quote(N.get<std::string>()));
      Names.push_back(N.get<std::string>());
    }
    std::sort(Names.begin(), Names.end());
    Names.erase(std::unique(Names.begin(), Names.end()), Names.end());
    if (Names != V->S->selectedParams()) {
      Status St = V->S->selectParams(Names);
      if (!St)
        raise(400, "cannot specialize", diagnosticLines(St.diagnostics()));
      V->SpecFailed = false;
      V->SpecDiagnostics.clear();
    }
  }

  std::vector<std::pair<std::string, double>> Values;
  if (B.contains("values")) {
    const json &Vs = B["values"];
    if (!Vs.is_object() || Vs.size() > 64)
      raise(400, "\"values\" must be an object of at most 64 name: number");
    std::vector<double> New = O.Params;
    for (const auto &[Name, Value] : Vs.items()) {
      int I = Sh.findParam(Name);
      if (I < 0)
        raise(404, "shader '" + Sh.name() + "' has no control parameter " +
                       quote(Name));
      if (!Value.is_number())
        raise(400, "the value of '" + Name + "' must be a number");
      New[I] = Value.get<double>();
      Values.push_back({Name, New[I]});
    }
    Status Ok = checkParamValues(Sh, New);
    if (!Ok)
      raise(400, "bad parameter value", diagnosticLines(Ok.diagnostics()));
  }
  bool Reshade = false;
  if (B.contains("reshade")) {
    if (!B["reshade"].is_boolean())
      raise(400, "\"reshade\" must be true or false");
    Reshade = B["reshade"].get<bool>();
  }

  if (Values.empty() && !Reshade)
    return sendFrame(*V, frameHeader(*V), Pixels::None, 0, T0, Res);

  // The values were checked above, so a failure here is the background
  // compile's: it is reported once, and the unspecialized shader serves on.
  auto T1 = Clock::now();
  Status St = Values.empty() ? V->S->reshade() : V->S->setValues(Values);
  double SessionMs = msSince(T1);
  if (!St) {
    V->SpecFailed = true;
    V->SpecDiagnostics = diagnosticLines(St.diagnostics());
    St = V->S->reshade();
    if (!St)
      raise(500, "cannot shade", diagnosticLines(St.diagnostics()));
  }
  shaded(*V);
  json H = frameHeader(*V);
  H["sessionMs"] = SessionMs;
  sendFrame(*V, H, Pixels::Object, Have, T0, Res);
}

void Viewer::handleReset(const json &B, httplib::Response &Res) {
  auto T0 = Clock::now();
  uint64_t Have = haveSeq(B);
  auto V = find(B);
  std::lock_guard<std::mutex> L(V->M);
  selectedIndex(*V);
  Status St = V->S->resetValues();
  if (!St) {
    V->SpecFailed = true;
    V->SpecDiagnostics = diagnosticLines(St.diagnostics());
    St = V->S->reshade();
    if (!St)
      raise(500, "cannot shade", diagnosticLines(St.diagnostics()));
  }
  shaded(*V);
  sendFrame(*V, frameHeader(*V), Pixels::Object, Have, T0, Res);
}

/// {session, width, height}: a new G-buffer at that size (a new Session),
/// keeping every object's shader and values, the selection and the set.
void Viewer::handleResize(const json &B, httplib::Response &Res) {
  int W = int(getInteger(B, "width", 1, MaxSide));
  int H = int(getInteger(B, "height", 1, MaxSide));
  checkSize(W, H);
  auto V = find(B);
  std::lock_guard<std::mutex> L(V->M);
  Result<GBuffer> G = [&] {
    std::lock_guard<std::mutex> C(CreateMutex);
    return renderGBuffer(Sc, W, H);
  }();
  if (!G)
    raise(400, "cannot render the G-buffer", diagnosticLines(G.diagnostics()));
  std::vector<std::vector<double>> Current;
  for (const ObjectShading &O : V->S->objects())
    Current.push_back(O.Params);
  std::vector<std::string> Params =
      V->Selected >= 0 ? V->S->selectedParams() : std::vector<std::string>{};
  rebuild(*V, G.take(), V->Initial, Current, V->Labels, V->Selected, Params);
  sendJson(Res, state(*V));
}

/// {session, object, shader}: opens another shader on an object (its values
/// start at the shader's defaults). A shader that does not compile is
/// answered 422 with its diagnostics, and nothing changes.
void Viewer::handleShader(const json &B, httplib::Response &Res) {
  std::string Id = getString(B, "shader", 300);
  auto V = find(B);
  std::lock_guard<std::mutex> L(V->M);
  int K = int(getInteger(B, "object", 0, 1 << 30));
  if (size_t(K) >= V->S->objects().size())
    raise(404, "no object " + std::to_string(K));
  std::string Label;
  auto Sh = Catalog.load(Id, Label);
  if (!Sh)
    raise(422, Label.empty() ? "the shader does not compile"
                             : Label + " does not compile",
          diagnosticLines(Sh.diagnostics()));
  std::vector<ObjectShading> Init = V->Initial;
  std::vector<std::vector<double>> Current;
  for (const ObjectShading &O : V->S->objects())
    Current.push_back(O.Params);
  Init[K].Program = *Sh;
  Init[K].Params = (*Sh)->defaultValues();
  Current[K].clear();
  std::vector<ShaderRef> Labels = V->Labels;
  Labels[K] = {Id, Label};
  rebuild(*V, GBuffer(V->S->gbuffer()), std::move(Init), Current,
          std::move(Labels), K, {});
  json J = state(*V);
  J["warnings"] = diagnosticLines((*Sh)->warnings());
  sendJson(Res, J);
}

bool isLoopbackHost(const std::string &Host) {
  std::string Name = Host;
  if (!Name.empty() && Name[0] == '[') {
    size_t End = Name.find(']');
    Name = End == std::string::npos ? Name : Name.substr(0, End + 1);
  } else if (size_t Colon = Name.find(':'); Colon != std::string::npos) {
    Name = Name.substr(0, Colon);
  }
  return Name == "127.0.0.1" || Name == "localhost" || Name == "[::1]";
}

std::string mimeType(const std::string &Path) {
  auto Ends = [&](const char *Ext) {
    size_t N = std::strlen(Ext);
    return Path.size() >= N && Path.compare(Path.size() - N, N, Ext) == 0;
  };
  if (Ends(".html"))
    return "text/html; charset=utf-8";
  if (Ends(".js"))
    return "text/javascript; charset=utf-8";
  if (Ends(".css"))
    return "text/css; charset=utf-8";
  if (Ends(".png"))
    return "image/png";
  if (Ends(".svg"))
    return "image/svg+xml";
  return "application/octet-stream";
}

void Viewer::install(httplib::Server &Svr, bool LoopbackOnly) {
  Svr.set_payload_max_length(MaxBody);
  Svr.set_keep_alive_max_count(1000);
  Svr.set_keep_alive_timeout(2);
  Svr.set_read_timeout(3);
  Svr.set_write_timeout(10);
  Svr.set_tcp_nodelay(true);
  // SO_REUSEADDR (a restart may bind at once) but not httplib's default
  // SO_REUSEPORT, with which a second server would silently share the port.
  Svr.set_socket_options([](socket_t Sock) {
    int Yes = 1;
    setsockopt(Sock, SOL_SOCKET, SO_REUSEADDR, &Yes, sizeof(Yes));
  });
  Svr.new_task_queue = [] { return new httplib::ThreadPool(16); };

  Svr.set_pre_routing_handler([LoopbackOnly](const httplib::Request &Q,
                                             httplib::Response &Res) {
    if (LoopbackOnly && !isLoopbackHost(Q.get_header_value("Host"))) {
      sendJson(Res, {{"error", "the Host header must name the loopback "
                               "(127.0.0.1 or localhost)"}},
               421);
      return httplib::Server::HandlerResponse::Handled;
    }
    // A declared length over the cap is refused before httplib reads (and
    // discards) the body.
    if (Q.has_header("Content-Length") &&
        (Q.get_header_value("Content-Length").size() > 9 ||
         std::stoull("0" + Q.get_header_value("Content-Length")) > MaxBody)) {
      Res.set_header("Connection", "close");
      sendJson(Res, {{"error", "the request body is too large"}}, 413);
      return httplib::Server::HandlerResponse::Handled;
    }
    if (Q.method == "POST" &&
        Q.get_header_value("Content-Type").rfind("application/json", 0) != 0) {
      sendJson(Res, {{"error", "POST bodies must be application/json"}}, 415);
      return httplib::Server::HandlerResponse::Handled;
    }
    return httplib::Server::HandlerResponse::Unhandled;
  });
  // Anything httplib answers itself (413, 404 for an unknown route, 400 for
  // a malformed request line) gets a JSON body too.
  Svr.set_error_handler(httplib::Server::HandlerWithResponse(
      [](const httplib::Request &, httplib::Response &Res) {
    if (!Res.body.empty())
      return httplib::Server::HandlerResponse::Unhandled;
    const char *What = Res.status == 413   ? "the request body is too large"
                       : Res.status == 414 ? "the request target is too long"
                       : Res.status == 404 ? "not found"
                       : Res.status == 405 ? "method not allowed"
                                           : "bad request";
    sendJson(Res, {{"error", What}}, Res.status);
    return httplib::Server::HandlerResponse::Handled;
  }));
  Svr.set_exception_handler([](const httplib::Request &, httplib::Response &Res,
                               std::exception_ptr) {
    sendJson(Res, {{"error", "internal error"}}, 500);
  });

  // The page: the embedded files only, looked up by exact path.
  Svr.Get(".*", [](const httplib::Request &Q, httplib::Response &Res) {
    std::string Path = Q.path == "/" ? "/index.html" : Q.path;
    for (const WebFile &F : WebFiles)
      if (Path == F.Path) {
        Res.set_header("Cache-Control", "no-cache");
        Res.set_header("X-Content-Type-Options", "nosniff");
        Res.set_header("Content-Security-Policy",
                       "default-src 'self'; img-src 'self' data: blob:");
        Res.set_content(reinterpret_cast<const char *>(F.Data), F.Size,
                        mimeType(Path).c_str());
        return;
      }
    sendJson(Res, {{"error", "not found: " + quote(Q.path)}}, 404);
  });

  using Member = void (Viewer::*)(const json &, httplib::Response &);
  auto Api = [&](const char *Path, Member Fn) {
    Svr.Post(Path, [this, Fn](const httplib::Request &Q,
                              httplib::Response &Res) {
      try {
        (this->*Fn)(parseBody(Q), Res);
      } catch (const HttpError &E) {
        json J = {{"error", E.Message}};
        if (!E.Diagnostics.empty())
          J["diagnostics"] = E.Diagnostics;
        sendJson(Res, J, E.Code);
      } catch (const json::exception &E) {
        sendJson(Res, {{"error", std::string("bad request: ") + E.what()}},
                 400);
      } catch (const std::bad_alloc &) {
        sendJson(Res, {{"error", "out of memory"}}, 503);
      }
    });
  };
  Api("/api/session", &Viewer::handleSession);
  Api("/api/state", &Viewer::handleState);
  Api("/api/frame", &Viewer::handleFrame);
  Api("/api/ids", &Viewer::handleIds);
  Api("/api/select", &Viewer::handleSelect);
  Api("/api/update", &Viewer::handleUpdate);
  Api("/api/reset", &Viewer::handleReset);
  Api("/api/resize", &Viewer::handleResize);
  Api("/api/shader", &Viewer::handleShader);
}

} // namespace

int runServe(const ServeOptions &O) {
  auto Sc = loadSceneOrDefault(O.ScenePath);
  if (!Sc)
    return fail(Sc.diagnostics());
  auto Shading = prepareShading(*Sc);
  if (!Shading)
    return fail(Shading.diagnostics());
  std::string Folder = !O.ShadersDir.empty() ? O.ShadersDir : Sc->Folder;
  if (!O.ShadersDir.empty()) {
    std::error_code EC;
    if (!fs::is_directory(O.ShadersDir, EC))
      return fail({Diagnostic::error("--shaders", "'" + O.ShadersDir +
                                                      "' is not a folder")});
  }
  int W = O.Width ? O.Width : Sc->Cam.Width;
  int H = O.Height ? O.Height : Sc->Cam.Height;
  if (size_t(W) * H > MaxViewerPixels || W > MaxSide || H > MaxSide)
    return fail({Diagnostic::error("--width", "the viewer's largest image "
                                              "is 3840x2160 pixels")});
  std::string SceneName =
      O.ScenePath.empty() ? "the default scene (Plate 1)"
                          : fs::path(O.ScenePath).filename().string();

  std::signal(SIGPIPE, SIG_IGN);
  Viewer V(Sc.take(), Shading.take(), SceneName, Folder, W, H,
           size_t(std::max(1, O.MaxSessions)));
  httplib::Server Svr;
  V.install(Svr, isLoopbackHost(O.Host) || O.Host == "::1");
  int Port = O.Port;
  if (Port == 0)
    Port = Svr.bind_to_any_port(O.Host);
  else if (!Svr.bind_to_port(O.Host, Port))
    Port = -1;
  if (Port < 0)
    return fail({Diagnostic::error(
        "--port", "cannot listen on " + O.Host + ":" + std::to_string(O.Port) +
                      " (in use, or the address is not this machine's)")});
  std::string HostPart = O.Host.find(':') != std::string::npos
                             ? "[" + O.Host + "]"
                             : O.Host;
  std::cout << "shaderjit viewer: " << SceneName << ", " << W << "x" << H
            << "\nserving on http://" << HostPart << ":" << Port << "/"
            << std::endl;
  if (!isLoopbackHost(O.Host) && O.Host != "::1")
    std::cerr << "warning: listening on " << O.Host
              << ", not the loopback: anyone who can reach this port can use "
                 "the viewer\n";
  if (!Svr.listen_after_bind())
    return fail({Diagnostic::error("serve", "the server stopped")});
  return 0;
}

} // namespace tool
} // namespace shaderjit
