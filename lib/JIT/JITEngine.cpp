//===- JITEngine.cpp - One ORC LLJIT per process with a symbol allow-list -===//
///
/// \file
/// 1. The engine is an ORC LLJIT for the host CPU at -O3 codegen, created
///    once per process. Its "process symbols" JITDylib is replaced by one
///    holding only allowedSymbols(): JIT'd code that names `system` or
///    `getenv` fails to link instead of reaching the host (ORC in LLVM 19
///    links every process symbol by default).
/// 2. Each compile optimizes its module with the O3 pipeline (loop and SLP
///    vectorization on; in fast mode with contraction allowed; the math
///    library is the shader's own IR in both modes, so no vector library is
///    registered), then generates a relocatable object and links it into a
///    JITDylib of its own (so names never clash and dropping a kernel frees its
///    code). The object is kept: the disk cache stores it and loadObject links
///    it again in a later process.
/// 3. A module of several kernels (a loader and its reader) is cut into one
///    module per kernel, each in a context of its own, optimized and
///    generated on a thread of its own: the cold latency of a
///    specialization is that of its larger kernel, not of both.
///
//===----------------------------------------------------------------------===//

#include "JIT/JIT.h"
#include "JIT/SharedDivisors.h"
#include "Support/AnalysisManagers.h"
#include "Support/ShadeABI.h"

#include "shaderjit/Timing.h"
#include "llvm/ADT/ScopeExit.h"
#include "llvm/Bitcode/BitcodeReader.h"
#include "llvm/Bitcode/BitcodeWriter.h"
#include "llvm/ExecutionEngine/Orc/ExecutionUtils.h"
#include "llvm/ExecutionEngine/Orc/JITTargetMachineBuilder.h"
#include "llvm/ExecutionEngine/Orc/LLJIT.h"
#include "llvm/ExecutionEngine/Orc/ThreadSafeModule.h"
#include "llvm/IR/InstIterator.h"
#include "llvm/IR/LegacyPassManager.h"
#include "llvm/IR/Module.h"
#include "llvm/IR/Operator.h"
#include "llvm/Passes/PassBuilder.h"
#include "llvm/Support/MemoryBuffer.h"
#include "llvm/Support/TargetSelect.h"
#include "llvm/Target/TargetMachine.h"
#include "llvm/TargetParser/Host.h"
#include "llvm/Transforms/IPO/GlobalDCE.h"

#include <atomic>
#include <cmath>
#include <cstring>
#include <math.h>
#include <mutex>
#include <thread>

using namespace llvm;

namespace shaderjit {

namespace {

using D1 = double (*)(double);
using D2 = double (*)(double, double);

/// The host functions JIT'd code may call: the C library's math (what the
/// dialect's library lowers to, plus what LLVM's optimizer and code
/// generator introduce for it) and the memory intrinsics' expansions.
std::atomic<TextureLookupFn> InstalledLookup{nullptr};

double textureLookup(double Handle, double S, double T, double DsDx,
                     double DtDx, double DsDy, double DtDy, int32_t Channel) {
  TextureLookupFn Fn = InstalledLookup.load(std::memory_order_acquire);
  return Fn ? Fn(Handle, S, T, DsDx, DtDx, DsDy, DtDy, Channel) : 0.0;
}

std::vector<std::pair<const char *, void *>> allowList() {
  return {
      {shadeabi::TextureLookup, (void *)textureLookup},
      {"sqrt", (void *)(D1)::sqrt},
      {"pow", (void *)(D2)::pow},
      {"exp", (void *)(D1)::exp},
      {"exp2", (void *)(D1)::exp2},
      {"exp10", (void *)(D1)::exp10},
      {"expm1", (void *)(D1)::expm1},
      {"log", (void *)(D1)::log},
      {"log2", (void *)(D1)::log2},
      {"log10", (void *)(D1)::log10},
      {"log1p", (void *)(D1)::log1p},
      {"sin", (void *)(D1)::sin},
      {"cos", (void *)(D1)::cos},
      {"tan", (void *)(D1)::tan},
      {"asin", (void *)(D1)::asin},
      {"acos", (void *)(D1)::acos},
      {"atan", (void *)(D1)::atan},
      {"atan2", (void *)(D2)::atan2},
      {"sinh", (void *)(D1)::sinh},
      {"cosh", (void *)(D1)::cosh},
      {"tanh", (void *)(D1)::tanh},
      {"floor", (void *)(D1)::floor},
      {"ceil", (void *)(D1)::ceil},
      {"trunc", (void *)(D1)::trunc},
      {"round", (void *)(D1)::round},
      {"rint", (void *)(D1)::rint},
      {"nearbyint", (void *)(D1)::nearbyint},
      {"fabs", (void *)(D1)::fabs},
      {"fmod", (void *)(D2)::fmod},
      {"fmin", (void *)(D2)::fmin},
      {"fmax", (void *)(D2)::fmax},
      {"hypot", (void *)(D2)::hypot},
      {"cbrt", (void *)(D1)::cbrt},
      {"ldexp", (void *)(double (*)(double, int))::ldexp},
      {"sincos", (void *)(void (*)(double, double *, double *))::sincos},
      {"memset", (void *)::memset},
      {"memcpy", (void *)::memcpy},
      {"memmove", (void *)::memmove},
  };
}

std::atomic<uint64_t> ModuleCounter{0};

/// Several relocatable objects as one blob (for the disk cache): each as a
/// decimal length, a newline, and its bytes.
std::string packObjects(const std::vector<std::string> &Objects) {
  std::string Blob;
  for (const std::string &O : Objects)
    Blob += std::to_string(O.size()) + "\n" + O;
  return Blob;
}

/// The objects of a blob packObjects wrote, as views into it.
Expected<std::vector<StringRef>> unpackObjects(StringRef Blob) {
  std::vector<StringRef> Objects;
  while (!Blob.empty()) {
    size_t NL = Blob.find('\n');
    unsigned long long Size = 0;
    if (NL == StringRef::npos || Blob.take_front(NL).getAsInteger(10, Size) ||
        Size > Blob.size() - NL - 1)
      return createStringError(inconvertibleErrorCode(),
                               "malformed kernel object blob");
    Objects.push_back(Blob.substr(NL + 1, Size));
    Blob = Blob.drop_front(NL + 1 + Size);
  }
  if (Objects.empty())
    return createStringError(inconvertibleErrorCode(),
                             "empty kernel object blob");
  return Objects;
}

} // namespace

struct JITEngine::Impl {
  std::unique_ptr<orc::LLJIT> J;
  orc::JITTargetMachineBuilder JTMB{Triple()};
  std::string Target;
};

struct CompiledModule::Impl {
  orc::ExecutionSession *ES = nullptr;
  orc::JITDylib *Dylib = nullptr;
};

CompiledModule::CompiledModule(std::unique_ptr<Impl> I) : P(std::move(I)) {}

CompiledModule::~CompiledModule() {
  if (P && P->Dylib)
    consumeError(P->ES->removeJITDylib(*P->Dylib));
}

void setTextureLookup(TextureLookupFn Fn) {
  InstalledLookup.store(Fn, std::memory_order_release);
}

JITEngine::JITEngine(std::unique_ptr<Impl> I) : P(std::move(I)) {}
JITEngine::~JITEngine() = default;

std::vector<std::string> JITEngine::allowedSymbols() {
  std::vector<std::string> Names;
  for (auto &[Name, Addr] : allowList())
    Names.push_back(Name);
  return Names;
}

const std::string &JITEngine::targetDescription() const { return P->Target; }

unsigned JITEngine::widestVectorBits() const {
  for (StringRef F : P->JTMB.getFeatures().getFeatures())
    if (F == "+avx512f")
      return 512;
  return 0;
}

Expected<JITEngine &> JITEngine::get() {
  static std::once_flag Once;
  static std::unique_ptr<JITEngine> Engine;
  static std::string Failure;
  std::call_once(Once, [] {
    InitializeNativeTarget();
    InitializeNativeTargetAsmPrinter();
    auto JTMB = orc::JITTargetMachineBuilder::detectHost();
    if (!JTMB) {
      Failure = toString(JTMB.takeError());
      return;
    }
    JTMB->setCodeGenOptLevel(CodeGenOptLevel::Aggressive);
    // What LLJIT itself uses with JITLink on x86-64: objects we emit
    // ourselves must match.
    JTMB->setRelocationModel(Reloc::PIC_);
    JTMB->setCodeModel(CodeModel::Small);
    // Only explicit fusion: exact mode must not contract a*b+c.
    JTMB->getOptions().AllowFPOpFusion = FPOpFusion::Strict;
    auto I = std::make_unique<Impl>();
    I->JTMB = *JTMB;
    I->Target = JTMB->getCPU() + " " + JTMB->getFeatures().getString();

    auto J =
        orc::LLJITBuilder()
            .setJITTargetMachineBuilder(*JTMB)
            .setPlatformSetUp(orc::setUpInactivePlatform)
            .setProcessSymbolsJITDylibSetup(
                [](orc::LLJIT &J) -> Expected<orc::JITDylibSP> {
                  auto &JD = J.getExecutionSession().createBareJITDylib(
                      "<shaderjit allowed host symbols>");
                  orc::SymbolMap Symbols;
                  for (auto &[Name, Addr] : allowList())
                    Symbols[J.mangleAndIntern(Name)] = {
                        orc::ExecutorAddr::fromPtr(Addr),
                        JITSymbolFlags::Exported | JITSymbolFlags::Callable};
                  if (Error E = JD.define(orc::absoluteSymbols(Symbols)))
                    return std::move(E);
                  return &JD;
                })
            .create();
    if (!J) {
      Failure = toString(J.takeError());
      return;
    }
    I->J = std::move(*J);
    // Link failures reach the caller through lookup(); nothing is printed.
    I->J->getExecutionSession().setErrorReporter(
        [](Error E) { consumeError(std::move(E)); });
    Engine = std::make_unique<JITEngine>(std::move(I));
  });
  if (!Engine)
    return createStringError(inconvertibleErrorCode(),
                             "cannot start the JIT: " + Failure);
  return *Engine;
}

void JITEngine::configureModule(Module &M) {
  M.setDataLayout(P->J->getDataLayout());
  M.setTargetTriple(P->J->getTargetTriple().str());
  for (Function &F : M) {
    if (F.isDeclaration())
      continue;
    F.addFnAttr("target-cpu", P->JTMB.getCPU());
    F.addFnAttr("target-features", P->JTMB.getFeatures().getString());
  }
}

void JITEngine::optimize(Module &M, MathMode Mode) {
  configureModule(M);
  auto TM = P->JTMB.createTargetMachine();
  if (!TM) {
    consumeError(TM.takeError());
    return;
  }
  if (Mode == MathMode::Fast) {
    // Let the backend fuse multiplies and adds.
    for (Function &F : M)
      for (Instruction &I : instructions(F))
        if (isa<FPMathOperator>(I))
          I.setHasAllowContract(true);
  }
  PipelineTuningOptions PTO;
  PTO.LoopVectorization = true;
  PTO.SLPVectorization = true;
  PassBuilder PB(TM->get(), PTO);
  AnalysisManagers AM(PB);
  ModulePassManager MPM;
  // What no kernel here uses (the shade bodies, inlined into the kernels;
  // another module's kernel) goes first: the pipeline's early function
  // passes would otherwise simplify it before its own dead-code elimination.
  MPM.addPass(GlobalDCEPass());
  MPM.addPass(PB.buildPerModuleDefaultPipeline(OptimizationLevel::O3));
  // On the vectorized code, whose divisions it rewrites with a branch.
  MPM.addPass(createModuleToFunctionPassAdaptor(SharedDivisorsPass()));
  MPM.run(M, AM.MAM);
}

Expected<std::string> JITEngine::emitObject(Module &M, MathMode Mode,
                                            double &OptimizeSeconds) {
  Stopwatch T0;
  optimize(M, Mode);
  // Name the offending symbol up front; linking would fail on it anyway.
  std::vector<std::string> Allowed = allowedSymbols();
  for (Function &F : M)
    if (F.isDeclaration() && !F.isIntrinsic() && !F.use_empty() &&
        std::find(Allowed.begin(), Allowed.end(), F.getName().str()) ==
            Allowed.end())
      return createStringError(inconvertibleErrorCode(),
                               "JIT'd code calls '" + F.getName().str() +
                                   "', which is not an allowed host symbol");
  OptimizeSeconds = T0.seconds();
  auto TM = P->JTMB.createTargetMachine();
  if (!TM)
    return TM.takeError();
  SmallVector<char, 0> Buffer;
  raw_svector_ostream OS(Buffer);
  legacy::PassManager PM;
  if ((*TM)->addPassesToEmitFile(PM, OS, nullptr, CodeGenFileType::ObjectFile))
    return createStringError(inconvertibleErrorCode(),
                             "the target cannot emit objects");
  PM.run(M);
  return std::string(Buffer.begin(), Buffer.end());
}

Expected<std::unique_ptr<CompiledModule>>
JITEngine::compile(std::unique_ptr<Module> M, std::unique_ptr<LLVMContext> Ctx,
                   const std::vector<std::string> &Names, MathMode Mode) {
  // The module must die before its context on every path; parameters are
  // destroyed in an unspecified order.
  auto Release = llvm::make_scope_exit([&] {
    M.reset();
    Ctx.reset();
  });
  for (const std::string &N : Names)
    if (!M->getFunction(N))
      return createStringError(inconvertibleErrorCode(),
                               "internal error: no function '" + N + "'");
  Stopwatch T0;
  // Kernels after the first go to modules of their own, each in its own
  // context (a context is single-threaded), optimized and generated on
  // threads of their own: a loader and its reader compile side by side.
  std::vector<std::unique_ptr<LLVMContext>> Ctxs;
  std::vector<std::unique_ptr<Module>> Parts;
  if (Names.size() > 1) {
    // The copies need only what the kernels use.
    {
      PassBuilder PB;
      AnalysisManagers AM(PB);
      GlobalDCEPass().run(*M, AM.MAM);
    }
    SmallVector<char, 0> Bitcode;
    {
      raw_svector_ostream OS(Bitcode);
      WriteBitcodeToFile(*M, OS);
    }
    for (size_t K = 1; K < Names.size(); ++K) {
      Ctxs.push_back(std::make_unique<LLVMContext>());
      auto Part = parseBitcodeFile(
          MemoryBufferRef(StringRef(Bitcode.data(), Bitcode.size()), "part"),
          *Ctxs.back());
      if (!Part)
        return Part.takeError();
      Parts.push_back(std::move(*Part));
    }
  }
  // Module K keeps kernel K alone, and everything else internal (the shade
  // function itself is inlined into the kernels): dead-code elimination in
  // the pipeline drops what only the others used, and no symbol is defined
  // twice.
  auto KeepOnly = [&](Module &Mod, size_t Keep) {
    for (size_t K = 0; K < Names.size(); ++K)
      if (K != Keep)
        Mod.getFunction(Names[K])->eraseFromParent();
    for (GlobalValue &G : Mod.global_values())
      if (!G.isDeclaration() && G.getName() != Names[Keep])
        G.setLinkage(GlobalValue::InternalLinkage);
  };
  KeepOnly(*M, 0);
  for (size_t K = 1; K < Names.size(); ++K)
    KeepOnly(*Parts[K - 1], K);

  std::vector<Expected<std::string>> Objects;
  std::vector<double> OptimizeSeconds(Names.size(), 0);
  for (size_t K = 0; K < Names.size(); ++K)
    Objects.emplace_back(std::string());
  std::vector<std::thread> Threads;
  for (size_t K = 1; K < Names.size(); ++K)
    Threads.emplace_back([&, K] {
      Objects[K] = emitObject(*Parts[K - 1], Mode, OptimizeSeconds[K]);
      Parts[K - 1].reset();
    });
  Objects[0] = emitObject(*M, Mode, OptimizeSeconds[0]);
  for (std::thread &T : Threads)
    T.join();
  Parts.clear();
  Ctxs.clear();
  M.reset();
  Ctx.reset();

  std::vector<std::string> Code;
  Error Failure = Error::success();
  for (Expected<std::string> &O : Objects) {
    if (!O)
      Failure = joinErrors(std::move(Failure), O.takeError());
    else
      Code.push_back(std::move(*O));
  }
  if (Failure)
    return std::move(Failure);
  double Optimize =
      *std::max_element(OptimizeSeconds.begin(), OptimizeSeconds.end());
  auto CM = loadObject(packObjects(Code), Names);
  if (!CM)
    return CM.takeError();
  (*CM)->Timings.Optimize = Optimize;
  (*CM)->Timings.Link = T0.seconds() - Optimize;
  return CM;
}

Expected<std::unique_ptr<CompiledModule>>
JITEngine::loadObject(const std::string &Object,
                      const std::vector<std::string> &Names) {
  Stopwatch T0;
  auto I = std::make_unique<CompiledModule::Impl>();
  I->ES = &P->J->getExecutionSession();
  auto JD =
      P->J->createJITDylib("<kernels " + std::to_string(ModuleCounter++) + ">");
  if (!JD)
    return JD.takeError();
  I->Dylib = &*JD;
  auto CM = std::make_unique<CompiledModule>(std::move(I));
  Expected<std::vector<StringRef>> Objects = unpackObjects(Object);
  if (!Objects)
    return Objects.takeError();
  for (StringRef O : *Objects)
    if (Error E = P->J->addObjectFile(
            *JD, MemoryBuffer::getMemBufferCopy(O, "<shaderjit kernels>")))
      return std::move(E);
  for (const std::string &N : Names) {
    auto Addr = P->J->lookup(*JD, N);
    if (!Addr)
      return Addr.takeError();
    CM->Symbols.push_back(Addr->toPtr<void *>());
  }
  CM->Object = Object;
  CM->Timings.Link = T0.seconds();
  return std::move(CM);
}

} // namespace shaderjit
