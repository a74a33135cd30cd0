//===- Specializer.cpp - Specialize, split and compile --------------------===//
///
/// \file
/// specialize(S, P):
/// 1. Parse a private copy of S's canonical module and mark the arguments
///    of P with "shaderjit.dependent".
/// 2. With KernelConfig::Reassociate, group the terms of sums and products
///    that do not depend on P (reassociateForCaching). Run the caching
///    analysis and split sj.shade into sj.loader and sj.reader with their
///    cache layout (lib/Analysis, lib/Transforms).
/// 3. If the reader is estimated to cost more than 85% of the original
///    (estimateCost), it would not pay for reading its cache: the reader is
///    then the original, and the loader shades the frame with it, caching
///    nothing.
/// 4. Wrap both in pixel loops (buildKernel) and compile them in one JIT
///    module. If splitting fails, the reader is the unspecialized shader and
///    the loader shades the frame with it: slower, never wrong.
///
//===----------------------------------------------------------------------===//

#include "Analysis/CachingAnalysis.h"
#include "Frontend/Frontend.h"
#include "JIT/JIT.h"
#include "Runtime/KernelRun.h"
#include "Runtime/Parallel.h"
#include "Runtime/SpecializationImpl.h"
#include "Support/AnalysisManagers.h"
#include "Support/ShadeABI.h"
#include "Transforms/Passes.h"
#include "Transforms/Reassociate.h"
#include "Transforms/SplitShader.h"
#include "shaderjit/Engine.h"
#include "shaderjit/Timing.h"

#include "llvm/IR/DebugInfo.h"
#include "llvm/IR/DebugInfoMetadata.h"
#include "llvm/IR/InstIterator.h"
#include "llvm/IR/LLVMContext.h"
#include "llvm/IR/Module.h"
#include "llvm/Passes/PassBuilder.h"
#include "llvm/Support/raw_ostream.h"

#include <atomic>
#include <set>

using namespace llvm;

namespace shaderjit {

namespace {

/// A reader estimated to cost more than this fraction of the original is
/// replaced by the original.
constexpr double MaxReaderCostRatio = 0.85;

std::string typeName(Type *T) {
  if (T->isDoubleTy())
    return "double";
  if (T->isFloatTy())
    return "float";
  if (T->isIntegerTy(1))
    return "bool";
  std::string S;
  raw_string_ostream OS(S);
  T->print(OS);
  return OS.str();
}

std::string valueName(const Value *V) {
  std::string S;
  raw_string_ostream OS(S);
  V->printAsOperand(OS, /*PrintType=*/false);
  return OS.str();
}

/// The position in the shader's own file of I: inside the shader's helper
/// functions where it was written; for inlined library code, the call in
/// the shader.
std::pair<unsigned, unsigned> shaderLocation(const Instruction &I,
                                             StringRef ShaderFile) {
  const DILocation *L = I.getDebugLoc().get();
  while (L && L->getFilename() != ShaderFile)
    L = L->getInlinedAt();
  if (!L)
    return {0, 0};
  return {L->getLine(), L->getColumn()};
}

std::string printFunction(const Function &F) {
  std::string S;
  raw_string_ostream OS(S);
  F.print(OS);
  return OS.str();
}

} // namespace

Status JITSpecialization::checkCache(const PixelSpan &Span,
                                     const CacheBuffer &Cache) const {
  if (Cache.Pixels < Span.size() || Cache.Pointers.size() != Info.Slots.size())
    return Diagnostic::error(ShaderName,
                             "the cache was not allocated for this span (" +
                                 std::to_string(Cache.Pixels) + " pixels for " +
                                 std::to_string(Span.size()) + ")");
  return Ok{};
}

Status JITSpecialization::runLoader(const PixelSpan &Span,
                                    const std::vector<double> &Uniforms,
                                    CacheBuffer &Cache,
                                    ColourPlanes &Out) const {
  static std::atomic<uint64_t> LastRun{0};
  if (Status St = checkUniforms(Uniforms, NumParams, ShaderName); !St)
    return St;
  if (HasLoader)
    if (Status St = checkCache(Span, Cache); !St)
      return St;
  // Without a split, the loader's colour is the unspecialized shader's.
  KernelArgs A = makeKernelArgs(Span, Uniforms, &Cache, &Out, Double);
  Cache.LoaderRun = Out.LoaderRun = 0;
  if (!runParallel(reinterpret_cast<KernelFn>(Code->symbols()[0]), A,
                   Span.size()))
    return budgetExceeded(ShaderName);
  Cache.LoaderRun = Out.LoaderRun = ++LastRun;
  return Ok{};
}

Status JITSpecialization::runReader(const PixelSpan &Span,
                                    const std::vector<double> &Uniforms,
                                    const CacheBuffer &Cache,
                                    ColourPlanes &Out) const {
  if (Status St = checkUniforms(Uniforms, NumParams, ShaderName); !St)
    return St;
  if (HasLoader)
    if (Status St = checkCache(Span, Cache); !St)
      return St;
  size_t Size = Double ? Out.R.size() : Out.Rf.size();
  if (!Cache.LoaderRun || Out.LoaderRun != Cache.LoaderRun ||
      Size != Span.size())
    return Diagnostic::error(
        ShaderName,
        !Cache.LoaderRun
            ? "the reader needs a cache filled by the loader"
            : "the reader updates the colour planes of the cache's latest "
              "loader run in place, and these are not those planes");
  KernelArgs A = makeKernelArgs(Span, Uniforms, &Cache, &Out, Double);
  if (!runParallel(reinterpret_cast<KernelFn>(Code->symbols().back()), A,
                   Span.size()))
    return budgetExceeded(ShaderName);
  return Ok{};
}

Result<CacheBuffer> Specialization::tryAllocateCache(size_t N) const {
  size_t PerPixel = info().BytesPerPixel;
  if (PerPixel && N > maxCacheBytes() / PerPixel)
    return Diagnostic::error(
        "<cache>",
        "the cache for " + std::to_string(N) + " pixels would need " +
            std::to_string((N * double(PerPixel)) / (1 << 20)) + " MiB (" +
            std::to_string(PerPixel) + " bytes per pixel); the limit is " +
            std::to_string(maxCacheBytes() >> 20) + " MiB");
  CacheBuffer C;
  C.Pixels = N;
  for (const CacheSlotInfo &Slot : info().Slots) {
    C.Planes.emplace_back(N * Slot.ElemBytes);
    C.Pointers.push_back(C.Planes.back().data());
  }
  return C;
}

CacheBuffer Specialization::allocateCache(size_t N) const {
  Result<CacheBuffer> C = tryAllocateCache(N);
  return C ? C.take() : CacheBuffer();
}

Result<std::shared_ptr<const Specialization>>
specialize(const Shader &S, const std::vector<std::string> &Params,
           const SpecializeOptions &Options) {
  return specializeSharingOriginal(S, Params, Options, nullptr);
}

Result<std::shared_ptr<const Specialization>> specializeSharingOriginal(
    const Shader &S, const std::vector<std::string> &Params,
    const SpecializeOptions &Options, const OriginalSource &Original) {
  auto Fail = [&](const std::string &Msg) {
    return Result<std::shared_ptr<const Specialization>>(
        Diagnostic::error(S.fileName(), Msg));
  };
  if (Params.empty())
    return Fail("specialize on at least one control parameter");
  if (Status C = checkKernelConfig(Options.Kernel, S.fileName()); !C)
    return C.diagnostics();
  Stopwatch T0;
  Expected<JITEngine &> Engine = JITEngine::get();
  if (!Engine)
    return Fail(toString(Engine.takeError()));
  auto Ctx = std::make_unique<LLVMContext>();
  Expected<std::unique_ptr<Module>> MOr = loadShaderModule(S, *Ctx);
  if (!MOr)
    return Fail(toString(MOr.takeError()));
  std::unique_ptr<Module> M = std::move(*MOr);
  Function *F = M->getFunction(shadeabi::ShadeFunction);

  SpecializationInfo Info;
  for (const std::string &P : Params) {
    int K = S.findParam(P);
    if (K < 0)
      return Fail("shader '" + S.name() + "' has no control parameter '" + P +
                  "'");
    if (std::find(Info.Params.begin(), Info.Params.end(), P) !=
        Info.Params.end())
      continue;
    Info.Params.push_back(P);
    F->addParamAttr(shadeabi::ArgFirstParam + K,
                    Attribute::get(*Ctx, shadeabi::DependentAttr));
  }
  Engine->configureModule(*M);

  PassBuilder PB;
  registerShaderjitPasses(PB);
  AnalysisManagers AM(PB);

  KernelOptions KOpts = kernelOptions(Options.Kernel, *Engine);
  std::vector<std::string> Names;
  if (Options.Kernel.Reassociate)
    reassociateForCaching(*F, AM.FAM);
  Expected<SplitResult> Split =
      splitShader(*F, AM.FAM, "sj.loader", "sj.reader");
  // Never slower than the original: a reader that saves little would lose
  // it to the cache's memory traffic.
  if (Split) {
    double ReaderCost = estimateCost(*Split->Reader);
    double OriginalCost = estimateCost(*F);
    if (ReaderCost > MaxReaderCostRatio * OriginalCost) {
      char Buf[160];
      snprintf(Buf, sizeof(Buf),
               "the reader would cost %.0f%% of the original shader "
               "(estimated), too little saving to read a %u-byte cache",
               100 * ReaderCost / OriginalCost, Split->Layout.bytesPerPixel());
      Info.ReaderIsOriginal = true;
      Info.Reason = Buf;
      if (Options.KeepIR) {
        Info.LoaderIR = printFunction(*Split->Loader);
        Info.ReaderIR = printFunction(*Split->Reader);
      }
      Split->Loader->eraseFromParent();
      Split->Reader->eraseFromParent();
      AM.FAM.clear();
      buildKernel(*M, *F, ReaderKernelName, KernelKind::Original, 0, KOpts);
      Names = {ReaderKernelName};
      Info.ReaderInputBytes = 24;
    }
  }
  if (Split && !Info.ReaderIsOriginal) {
    for (const CachePlane &P : Split->Layout.Planes) {
      CacheSlotInfo Slot;
      Slot.ElemBytes = P.ElemBytes;
      Slot.Type = typeName(P.Values.front()->getType());
      for (const Instruction *V : P.Values) {
        Slot.Values.push_back(valueName(V));
        std::string Text;
        raw_string_ostream OS(Text);
        V->print(OS);
        Slot.Instructions.push_back(StringRef(OS.str()).trim().str());
        Slot.Locations.push_back(shaderLocation(*V, S.fileName()));
      }
      Info.Slots.push_back(std::move(Slot));
    }
    Info.BytesPerPixel = Split->Layout.bytesPerPixel();
    if (Options.KeepIR) {
      Info.LoaderIR = printFunction(*Split->Loader);
      Info.ReaderIR = printFunction(*Split->Reader);
    }
    for (unsigned K = 0; K < shadeabi::ArgFirstParam; ++K)
      if (shadeabi::isPixelArg(K) && !Split->Reader->getArg(K)->use_empty())
        Info.ReaderInputBytes += 4;
    unsigned NumPlanes = Split->Layout.Planes.size();
    Info.ReaderChannels =
        AM.FAM.getResult<CachingAnalysis>(*F).readerChannels();
    buildKernel(*M, *Split->Loader, LoaderKernelName, KernelKind::Loader,
                NumPlanes, KOpts);
    buildKernel(*M, *Split->Reader, ReaderKernelName, KernelKind::Reader,
                NumPlanes, KOpts, Info.ReaderChannels);
    Names = {LoaderKernelName, ReaderKernelName};
  } else if (!Split) {
    Info.Unspecialized = true;
    Info.Reason = toString(Split.takeError());
    Info.ReaderInputBytes = 24;
    buildKernel(*M, *F, ReaderKernelName, KernelKind::Original, 0, KOpts);
    Names = {ReaderKernelName};
  }
  if (Options.KeepIR) {
    raw_string_ostream OS(Info.Classification);
    AM.FAM.getResult<CachingAnalysis>(*F).print(OS, *F);
  }
  const ParamDependence &Deps = AM.FAM.getResult<DependenceAnalysis>(*F);
  std::set<std::pair<unsigned, unsigned>> Marks;
  for (Instruction &I : instructions(*F))
    if (Deps.isDependent(&I) && !isa<PHINode>(I) && !I.isTerminator())
      if (auto Loc = shaderLocation(I, S.fileName()); Loc.first)
        Marks.insert(Loc);
  Info.DependentMarks.assign(Marks.begin(), Marks.end());
  AM.FAM.clear();
  // Debug locations served the explanation; code generation needs none.
  StripDebugInfo(*M);
  Info.Timings.Analysis = T0.seconds();

  // A reader that is the original shader (not reassociated, which the
  // original kernel is not) is the original kernel's code: no second copy
  // to compile.
  std::shared_ptr<const CompiledModule> Code;
  bool HasLoader = Names.size() == 2;
  if (!HasLoader && Original && !Options.Kernel.Reassociate) {
    Result<std::shared_ptr<const OriginalKernel>> K = Original();
    if (!K)
      return K.diagnostics();
    Code = originalCode(**K);
  }
  if (!Code) {
    auto Compiled =
        Engine->compile(std::move(M), std::move(Ctx), Names, KOpts.Mode);
    if (!Compiled)
      return Fail(toString(Compiled.takeError()));
    Info.Timings.Optimize = (*Compiled)->timings().Optimize;
    Info.Timings.Link = (*Compiled)->timings().Link;
    Code = std::move(*Compiled);
  }
  auto Spec = std::make_shared<JITSpecialization>(
      std::move(Code), std::move(Info), KOpts.DoubleOutput, HasLoader);
  Spec->ShaderName = S.fileName();
  Spec->NumParams = unsigned(S.params().size());
  return std::shared_ptr<const Specialization>(Spec);
}

} // namespace shaderjit
