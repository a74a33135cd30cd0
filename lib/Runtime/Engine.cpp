//===- Engine.cpp - Specializations on demand, cached in memory and on disk
//===//
///
/// \file
/// Engine::specialize:
/// 1. The key is the shader's IR hash, the sorted parameter set, the kernel
///    options, the LLVM version and the JIT's CPU and features.
/// 2. Memory: a map from key to a shared future, under one mutex; a second
///    request for a key being compiled waits for the first.
/// 3. Disk: one file per key under the cache folder, holding the whole key,
///    the specialization's description (JSON) and its relocatable object,
///    with a checksum over all of it. A file whose magic, lengths, key,
///    checksum or description do not match is ignored and rebuilt; it is
///    never linked.
/// 4. Otherwise compile (Specializer.cpp) and write the file atomically
///    (temporary file, then rename).
///
//===----------------------------------------------------------------------===//

#include "shaderjit/Engine.h"
#include "Runtime/KernelRun.h"
#include "Runtime/SpecializationImpl.h"
#include "shaderjit/Timing.h"

#include "llvm/Config/llvm-config.h"
#include "llvm/Support/xxhash.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <future>
#include <map>
#include <mutex>
#include <unistd.h>

namespace shaderjit {

namespace {

// Format 4: the object blob holds one object per kernel (JITEngine).
// Format 6: kernels read the surface coordinates (KernelArgs).
constexpr char Magic[8] = {'S', 'J', 'C', 'A', 'C', 'H', 'E', '6'};

std::string defaultCacheDir() {
  if (const char *D = std::getenv("SHADERJIT_CACHE_DIR"); D && *D)
    return D;
  if (const char *X = std::getenv("XDG_CACHE_HOME"); X && *X)
    return std::string(X) + "/shaderjit";
  if (const char *H = std::getenv("HOME"); H && *H)
    return std::string(H) + "/.cache/shaderjit";
  return "";
}

std::string hex64(uint64_t V) {
  char Buf[17];
  snprintf(Buf, sizeof(Buf), "%016llx", static_cast<unsigned long long>(V));
  return Buf;
}

nlohmann::json toJson(const SpecializationInfo &I, bool HasLoader) {
  nlohmann::json Slots = nlohmann::json::array();
  for (const CacheSlotInfo &S : I.Slots)
    Slots.push_back({{"bytes", S.ElemBytes},
                     {"type", S.Type},
                     {"values", S.Values},
                     {"instructions", S.Instructions},
                     {"locations", S.Locations}});
  return {{"params", I.Params},
          {"slots", Slots},
          {"bytes_per_pixel", I.BytesPerPixel},
          {"reader_input_bytes", I.ReaderInputBytes},
          {"reader_channels", I.ReaderChannels},
          {"unspecialized", I.Unspecialized},
          {"reader_is_original", I.ReaderIsOriginal},
          {"reason", I.Reason},
          {"marks", I.DependentMarks},
          {"has_loader", HasLoader}};
}

/// Parses a description; false on any mismatch.
bool fromJson(const std::string &Text, SpecializationInfo &I, bool &HasLoader) {
  try {
    nlohmann::json J = nlohmann::json::parse(Text);
    I.Params = J.at("params").get<std::vector<std::string>>();
    for (const auto &S : J.at("slots")) {
      CacheSlotInfo Slot;
      Slot.ElemBytes = S.at("bytes").get<unsigned>();
      Slot.Type = S.at("type").get<std::string>();
      Slot.Values = S.at("values").get<std::vector<std::string>>();
      Slot.Instructions = S.at("instructions").get<std::vector<std::string>>();
      Slot.Locations =
          S.at("locations").get<std::vector<std::pair<unsigned, unsigned>>>();
      if (Slot.ElemBytes == 0 || Slot.ElemBytes > 8)
        return false;
      I.Slots.push_back(std::move(Slot));
    }
    I.BytesPerPixel = J.at("bytes_per_pixel").get<unsigned>();
    I.ReaderInputBytes = J.at("reader_input_bytes").get<unsigned>();
    I.ReaderChannels = J.at("reader_channels").get<unsigned>();
    if (I.ReaderChannels > 0b111)
      return false;
    I.Unspecialized = J.at("unspecialized").get<bool>();
    I.ReaderIsOriginal = J.at("reader_is_original").get<bool>();
    I.Reason = J.at("reason").get<std::string>();
    I.DependentMarks =
        J.at("marks").get<std::vector<std::pair<unsigned, unsigned>>>();
    HasLoader = J.at("has_loader").get<bool>();
    unsigned Sum = 0;
    for (const CacheSlotInfo &S : I.Slots)
      Sum += S.ElemBytes;
    return Sum == I.BytesPerPixel;
  } catch (const std::exception &) {
    return false;
  }
}

void appendU64(std::string &Out, uint64_t V) {
  Out.append(reinterpret_cast<const char *>(&V), 8);
}

bool readU64(const std::string &In, size_t &Pos, uint64_t &V) {
  if (In.size() < 8 || Pos > In.size() - 8)
    return false;
  std::memcpy(&V, In.data() + Pos, 8);
  Pos += 8;
  return true;
}

bool readBlob(const std::string &In, size_t &Pos, std::string &Out) {
  uint64_t N;
  if (!readU64(In, Pos, N) || N > In.size() - Pos)
    return false;
  Out.assign(In, Pos, N);
  Pos += N;
  return true;
}

} // namespace

struct Engine::Impl {
  EngineOptions Options;
  std::string Dir;
  mutable std::mutex Mutex;
  EngineStats Stats;
  std::map<std::string,
           std::shared_future<Result<std::shared_ptr<const Specialization>>>>
      Specializations;
  std::map<std::string,
           std::shared_future<Result<std::shared_ptr<const OriginalKernel>>>>
      Originals;

  std::shared_ptr<const Specialization> loadFromDisk(const std::string &Key,
                                                     const std::string &Path,
                                                     bool Double,
                                                     const Shader &S);
  void storeToDisk(const std::string &Key, const std::string &Path,
                   const JITSpecialization &S);
};

Engine::Engine(EngineOptions Options) : P(std::make_unique<Impl>()) {
  P->Options = std::move(Options);
  if (P->Options.DiskCache)
    P->Dir =
        P->Options.CacheDir.empty() ? defaultCacheDir() : P->Options.CacheDir;
}

Engine::~Engine() = default;

EngineStats Engine::stats() const {
  std::lock_guard<std::mutex> L(P->Mutex);
  return P->Stats;
}

const std::string &Engine::cacheDir() const { return P->Dir; }

std::string Engine::cacheKey(const Shader &S,
                             const std::vector<std::string> &Params,
                             const KernelConfig &Config) {
  std::vector<std::string> Sorted = Params;
  std::sort(Sorted.begin(), Sorted.end());
  Sorted.erase(std::unique(Sorted.begin(), Sorted.end()), Sorted.end());
  std::string Key = "shaderjit-kernels-5|" + S.irHash() + "|";
  for (const std::string &N : Sorted)
    Key += N + ",";
  Key += Config.Fast ? "|fast" : "|exact";
  Key += Config.DoubleOutput ? "|f64" : "|f32";
  if (Config.Reassociate && !Params.empty())
    Key += "|reassociate";
  if (!Config.Strips)
    Key += "|no-strips";
  if (Config.Interleave)
    Key += "|interleave-" + std::to_string(Config.Interleave);
  Key += "|llvm-" LLVM_VERSION_STRING "|";
  if (auto E = JITEngine::get())
    Key += "vector-" + std::to_string(kernelOptions(Config, *E).VectorBits) +
           "|" + E->targetDescription();
  else
    llvm::consumeError(E.takeError());
  return Key;
}

std::string Engine::cachePath(const std::string &Key) const {
  if (P->Dir.empty())
    return "";
  return P->Dir + "/" + hex64(llvm::xxh3_64bits(Key)) + ".sjk";
}

std::shared_ptr<const Specialization>
Engine::Impl::loadFromDisk(const std::string &Key, const std::string &Path,
                           bool Double, const Shader &S) {
  std::ifstream In(Path, std::ios::binary);
  if (!In)
    return nullptr;
  std::string Data((std::istreambuf_iterator<char>(In)),
                   std::istreambuf_iterator<char>());
  auto Reject = [&]() -> std::shared_ptr<const Specialization> {
    std::lock_guard<std::mutex> L(Mutex);
    ++Stats.DiskRejects;
    return nullptr;
  };
  if (Data.size() < sizeof(Magic) + 8 ||
      std::memcmp(Data.data(), Magic, sizeof(Magic)) != 0)
    return Reject();
  uint64_t Sum;
  size_t SumPos = Data.size() - 8;
  std::memcpy(&Sum, Data.data() + SumPos, 8);
  if (Sum != llvm::xxh3_64bits(llvm::StringRef(Data.data(), SumPos)))
    return Reject();
  std::string StoredKey, Json, Object;
  size_t Pos = sizeof(Magic);
  Data.resize(SumPos);
  if (!readBlob(Data, Pos, StoredKey) || !readBlob(Data, Pos, Json) ||
      !readBlob(Data, Pos, Object) || Pos != Data.size() || StoredKey != Key)
    return Reject();
  SpecializationInfo Info;
  bool HasLoader = false;
  if (!fromJson(Json, Info, HasLoader))
    return Reject();
  auto E = JITEngine::get();
  if (!E) {
    llvm::consumeError(E.takeError());
    return nullptr;
  }
  std::vector<std::string> Names = {ReaderKernelName};
  if (HasLoader)
    Names.insert(Names.begin(), LoaderKernelName);
  Stopwatch T0;
  auto Code = E->loadObject(Object, Names);
  if (!Code) {
    llvm::consumeError(Code.takeError());
    return Reject();
  }
  Info.Timings.Link = T0.seconds();
  auto Spec = std::make_shared<JITSpecialization>(
      std::move(*Code), std::move(Info), Double, HasLoader);
  Spec->ShaderName = S.fileName();
  Spec->NumParams = unsigned(S.params().size());
  return Spec;
}

void Engine::Impl::storeToDisk(const std::string &Key, const std::string &Path,
                               const JITSpecialization &S) {
  std::error_code EC;
  std::filesystem::create_directories(Dir, EC);
  if (EC)
    return;
  const std::string Json = toJson(S.info(), S.hasLoader()).dump();
  std::string Data(Magic, sizeof(Magic));
  for (const std::string *Blob : {&Key, &Json, &S.code().objectCode()}) {
    appendU64(Data, Blob->size());
    Data += *Blob;
  }
  appendU64(Data, llvm::xxh3_64bits(Data));
  std::string Tmp = Path + ".tmp." + std::to_string(::getpid()) + "." +
                    hex64(reinterpret_cast<uintptr_t>(&S));
  {
    std::ofstream Out(Tmp, std::ios::binary | std::ios::trunc);
    Out.write(Data.data(), std::streamsize(Data.size()));
    if (!Out)
      return (void)std::filesystem::remove(Tmp, EC);
  }
  std::filesystem::rename(Tmp, Path, EC);
  if (EC)
    std::filesystem::remove(Tmp, EC);
}

Result<std::shared_ptr<const Specialization>>
Engine::specialize(const Shader &S, const std::vector<std::string> &Params,
                   const SpecializeOptions &Options) {
  // Requests for IR text are for inspection: always compile them fresh.
  if (Options.KeepIR)
    return shaderjit::specialize(S, Params, Options);
  for (const std::string &N : Params)
    if (S.findParam(N) < 0)
      return Diagnostic::error(S.fileName(),
                               "shader '" + S.name() +
                                   "' has no control parameter '" + N + "'");
  if (Params.empty())
    return Diagnostic::error(S.fileName(),
                             "specialize on at least one control parameter");
  std::string Key = cacheKey(S, Params, Options.Kernel);
  using R = Result<std::shared_ptr<const Specialization>>;
  std::promise<R> Promise;
  {
    std::unique_lock<std::mutex> L(P->Mutex);
    auto It = P->Specializations.find(Key);
    if (It != P->Specializations.end()) {
      ++P->Stats.MemoryHits;
      auto F = It->second;
      L.unlock();
      return F.get();
    }
    P->Specializations[Key] = Promise.get_future().share();
  }
  std::string Path = cachePath(Key);
  std::shared_ptr<const Specialization> FromDisk;
  if (!Path.empty())
    FromDisk = P->loadFromDisk(Key, Path, Options.Kernel.DoubleOutput, S);
  R Out = FromDisk ? R(FromDisk)
                   : specializeSharingOriginal(S, Params, Options, [&] {
                       return original(S, Options.Kernel);
                     });
  {
    std::lock_guard<std::mutex> L(P->Mutex);
    if (FromDisk)
      ++P->Stats.DiskHits;
    else if (Out)
      ++P->Stats.Compiles;
    if (!Out)
      P->Specializations.erase(Key);
  }
  if (Out && !FromDisk && !Path.empty())
    P->storeToDisk(Key, Path, static_cast<const JITSpecialization &>(**Out));
  Promise.set_value(Out);
  return Out;
}

Result<std::shared_ptr<const OriginalKernel>>
Engine::original(const Shader &S, const KernelConfig &Config) {
  std::string Key = cacheKey(S, {}, Config);
  using R = Result<std::shared_ptr<const OriginalKernel>>;
  std::promise<R> Promise;
  {
    std::unique_lock<std::mutex> L(P->Mutex);
    auto It = P->Originals.find(Key);
    if (It != P->Originals.end()) {
      auto F = It->second;
      L.unlock();
      return F.get();
    }
    P->Originals[Key] = Promise.get_future().share();
  }
  R Out = compileOriginal(S, Config);
  if (!Out) {
    std::lock_guard<std::mutex> L(P->Mutex);
    P->Originals.erase(Key);
  }
  Promise.set_value(Out);
  return Out;
}

} // namespace shaderjit
