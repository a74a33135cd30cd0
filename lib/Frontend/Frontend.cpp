//===- Frontend.cpp - Compile a shader in-process through clang -----------===//
///
/// \file
/// Shader::compileFile / compileSource:
///
/// 1. The shader text and the dialect header live in an in-memory file
///    system: the compile reads nothing else from disk, and the header is
///    included implicitly, so the paper's Figure 1 compiles as printed.
/// 2. clang runs as `-O2 -Xclang -disable-llvm-passes` (not -O0, which would
///    mark every function optnone), `-fno-math-errno` (math calls become
///    pure intrinsics) and `-ffp-contract=off` (no fused multiply-add forms
///    differently in split code). The IR is target-neutral but for
///    `-DSJM_FMA` on hosts with FMA (the math library's exact products, the
///    same bits either way); the JIT sets its own CPU and features on every
///    function it compiles.
/// 3. A preprocessor-only pass refuses `::`, on which clang's C parser can
///    loop forever (ScopeTokenScan).
/// 4. The dialect checker runs on the AST before IR emission; clang's own
///    errors and the checker's are collected as Diagnostic values.
/// 5. canonicalizeShader turns the module into the scalar `sj.shade`, which
///    is kept as bitcode: each specialization parses its own copy in its own
///    LLVMContext, so specializations compile in parallel without locks.
///
//===----------------------------------------------------------------------===//

#include "Frontend/Frontend.h"
#include "Support/ShadeABI.h"
#include "shaderjit/InputFile.h"
#include "shaderjit/Timing.h"

#include "clang/Basic/DiagnosticOptions.h"
#include "clang/CodeGen/CodeGenAction.h"
#include "clang/Frontend/CompilerInstance.h"
#include "clang/Frontend/CompilerInvocation.h"
#include "clang/Frontend/FrontendActions.h"
#include "clang/Frontend/MultiplexConsumer.h"
#include "clang/Frontend/Utils.h"
#include "clang/Lex/Preprocessor.h"
#include "llvm/Bitcode/BitcodeWriter.h"
#include "llvm/IR/LLVMContext.h"
#include "llvm/IR/Module.h"
#include "llvm/Support/Error.h"
#include "llvm/Support/FileSystem.h"
#include "llvm/Support/MemoryBuffer.h"
#include "llvm/Support/Path.h"
#include "llvm/Support/VirtualFileSystem.h"
#include "llvm/Support/xxhash.h"
#include "llvm/TargetParser/Host.h"

#include <cmath>
#include <optional>

namespace shaderjit {

namespace {
#include "ShippedShaders.inc" // ShippedShaders[], DialectHeaders[]

constexpr const char *HeaderDir = "/__shaderjit";
constexpr const char *HeaderPath = "/__shaderjit/shaderjit.h";

/// Collects clang's diagnostics as Diagnostic values.
class CollectingConsumer : public clang::DiagnosticConsumer {
public:
  explicit CollectingConsumer(std::vector<Diagnostic> &Out) : Out(Out) {}

  void HandleDiagnostic(clang::DiagnosticsEngine::Level L,
                        const clang::Diagnostic &Info) override {
    clang::DiagnosticConsumer::HandleDiagnostic(L, Info);
    Diagnostic D;
    switch (L) {
    case clang::DiagnosticsEngine::Ignored:
      return;
    case clang::DiagnosticsEngine::Note:
    case clang::DiagnosticsEngine::Remark:
      D.Severity = Diagnostic::Level::Note;
      break;
    case clang::DiagnosticsEngine::Warning:
      D.Severity = Diagnostic::Level::Warning;
      break;
    default:
      D.Severity = Diagnostic::Level::Error;
      break;
    }
    llvm::SmallString<256> Msg;
    Info.FormatDiagnostic(Msg);
    D.Message = Msg.str().str();
    if (Info.hasSourceManager() && Info.getLocation().isValid()) {
      const clang::SourceManager &SM = Info.getSourceManager();
      clang::PresumedLoc P =
          SM.getPresumedLoc(SM.getFileLoc(Info.getLocation()));
      if (P.isValid()) {
        D.File = P.getFilename();
        D.Line = P.getLine();
        D.Column = P.getColumn();
      }
    }
    // Nested constructs (m[0][1]) can report the same error twice.
    for (const Diagnostic &Prev : Out)
      if (Prev.str() == D.str())
        return;
    Out.push_back(std::move(D));
  }

private:
  std::vector<Diagnostic> &Out;
};

/// Emits IR with the dialect checker in front of code generation.
class ShaderAction : public clang::EmitLLVMOnlyAction {
public:
  ShaderAction(llvm::LLVMContext *Ctx, ShaderInterface &Iface)
      : clang::EmitLLVMOnlyAction(Ctx), Iface(Iface) {}

protected:
  std::unique_ptr<clang::ASTConsumer>
  CreateASTConsumer(clang::CompilerInstance &CI,
                    llvm::StringRef InFile) override {
    auto CodeGen = clang::EmitLLVMOnlyAction::CreateASTConsumer(CI, InFile);
    if (!CodeGen)
      return nullptr;
    std::vector<std::unique_ptr<clang::ASTConsumer>> Consumers;
    Consumers.push_back(createDialectChecker(CI, Iface));
    Consumers.push_back(std::move(CodeGen));
    return std::make_unique<clang::MultiplexConsumer>(std::move(Consumers));
  }

private:
  ShaderInterface &Iface;
};

/// Clang 17 to 19 loop forever parsing `::` right after `(` in C
/// (llvm/llvm-project#195367), and `::` means nothing in the dialect. This
/// pass over the preprocessed tokens (so a `::` made by `##` is seen too)
/// refuses it before the parser runs.
class ScopeTokenScan : public clang::PreprocessorFrontendAction {
public:
  /// The first `::`, where the file's own line markers say it is.
  std::optional<Diagnostic> Found;

protected:
  void ExecuteAction() override {
    clang::Preprocessor &PP = getCompilerInstance().getPreprocessor();
    PP.EnterMainSourceFile();
    clang::Token Tok;
    do {
      PP.Lex(Tok);
      if (Tok.is(clang::tok::coloncolon)) {
        clang::PresumedLoc L =
            PP.getSourceManager().getPresumedLoc(Tok.getLocation());
        Found = Diagnostic::error(L.isValid() ? L.getFilename() : "",
                                  "'::' is not part of the shader dialect",
                                  L.isValid() ? L.getLine() : 0,
                                  L.isValid() ? L.getColumn() : 0);
        return;
      }
    } while (Tok.isNot(clang::tok::eof));
  }
};

/// The math library's exact products take one fused multiply-add where the
/// host CPU, the JIT's target, has it, and Dekker's splitting elsewhere:
/// the same bits (shaderjit_math.h, sjm_two_prod), an FMA's 2 operations
/// against the split's 17. The define is in the bitcode's hash, so cached
/// kernels never mix the two.
const char *exactProductDefine(ExactProducts Products) {
  return Products == ExactProducts::Host && hostFusesExactProducts()
             ? "-DSJM_FMA"
             : "-USJM_FMA";
}

std::string hashHex(llvm::StringRef Data) {
  char Buf[17];
  snprintf(Buf, sizeof(Buf), "%016llx",
           static_cast<unsigned long long>(llvm::xxh3_64bits(Data)));
  return Buf;
}

} // namespace

struct Shader::Impl {
  std::string Name, FileName, Source, Bitcode, IRHash;
  std::vector<ParamInfo> Params;
  std::vector<Diagnostic> Warnings;
  FrontendTimings Timings;
};

Shader::Shader(std::unique_ptr<Impl> I) : P(std::move(I)) {}
Shader::~Shader() = default;

const std::string &Shader::name() const { return P->Name; }
const std::string &Shader::fileName() const { return P->FileName; }
const std::string &Shader::source() const { return P->Source; }
const std::vector<ParamInfo> &Shader::params() const { return P->Params; }
const std::string &Shader::irHash() const { return P->IRHash; }
const std::string &Shader::bitcode() const { return P->Bitcode; }
const FrontendTimings &Shader::timings() const { return P->Timings; }
const std::vector<Diagnostic> &Shader::warnings() const { return P->Warnings; }

int Shader::findParam(const std::string &Name) const {
  for (size_t K = 0; K < P->Params.size(); ++K)
    if (P->Params[K].Name == Name)
      return int(K);
  return -1;
}

std::vector<double> Shader::defaultValues() const {
  std::vector<double> V;
  for (const ParamInfo &I : P->Params)
    V.push_back(I.Type == ParamInfo::Kind::Int ? std::round(I.Default)
                                               : I.Default);
  return V;
}

std::optional<std::string> Shader::shippedSource(const std::string &Name) {
  for (const auto &S : ShippedShaders)
    if (Name == S.Name)
      return std::string(S.Source);
  return std::nullopt;
}

std::vector<std::string> Shader::shippedNames() {
  std::vector<std::string> Names;
  for (const auto &S : ShippedShaders)
    Names.push_back(S.Name);
  return Names;
}

Result<std::shared_ptr<const Shader>>
Shader::compileFile(const std::string &Path) {
  auto Text = readInputFile(Path, "shader file", MaxShaderSourceBytes);
  if (!Text)
    return Text.diagnostics();
  return compileSource(*Text, Path);
}

bool hostFusesExactProducts() {
  static const bool HasFMA = llvm::sys::getHostCPUFeatures().lookup("fma");
  return HasFMA;
}

Result<std::shared_ptr<const Shader>>
Shader::compileSource(const std::string &Source, const std::string &Name) {
  return compileShaderSource(Source, Name, ExactProducts::Host);
}

Result<std::shared_ptr<const Shader>>
compileShaderSource(const std::string &Source, const std::string &Name,
                    ExactProducts Products) {
  Stopwatch T0;
  auto I = std::make_unique<Shader::Impl>();
  I->FileName = Name;
  I->Source = Source;
  std::vector<Diagnostic> Diags;

  // Only the shader and the dialect headers exist for this compile.
  auto FS = llvm::makeIntrusiveRefCnt<llvm::vfs::InMemoryFileSystem>();
  llvm::SmallString<256> Cwd;
  llvm::sys::fs::current_path(Cwd);
  FS->setCurrentWorkingDirectory(Cwd);
  std::string MainName = Name.empty() ? std::string("shader.c") : Name;
  FS->addFile(MainName, 0,
              llvm::MemoryBuffer::getMemBufferCopy(Source, MainName));
  for (const EmbeddedFile &H : DialectHeaders) {
    std::string Path = std::string(HeaderDir) + "/" + H.Name;
    FS->addFile(Path, 0, llvm::MemoryBuffer::getMemBuffer(H.Text, Path));
  }

  std::vector<const char *> Args = {"clang",
                                    "-c",
                                    "-x",
                                    "c",
                                    "-std=c11",
                                    "-O2",
                                    "-Xclang",
                                    "-disable-llvm-passes",
                                    "-fno-math-errno",
                                    "-ffp-contract=off",
                                    "-nostdinc",
                                    "-fno-stack-protector",
                                    "-gline-tables-only",
                                    "-fno-discard-value-names",
                                    "-fno-finite-loops",
                                    "-fno-ident",
                                    "-ferror-limit=50",
                                    "-fmessage-length=0",
                                    "-fno-color-diagnostics",
                                    "-fno-caret-diagnostics",
                                    exactProductDefine(Products),
                                    "-Werror=uninitialized",
                                    "-Werror=sometimes-uninitialized",
                                    "-Werror=return-type",
                                    "-Werror=implicit-int",
                                    "-Werror=implicit-function-declaration",
                                    "-Werror=incompatible-pointer-types",
                                    "-Werror=int-conversion",
                                    "-I",
                                    HeaderDir,
                                    "-include",
                                    HeaderPath,
                                    MainName.c_str()};

  CollectingConsumer Consumer(Diags);
  auto DiagOpts = llvm::makeIntrusiveRefCnt<clang::DiagnosticOptions>();
  auto DiagEngine = clang::CompilerInstance::createDiagnostics(
      DiagOpts.get(), &Consumer, /*ShouldOwnClient=*/false);
  clang::CreateInvocationOptions CIOpts;
  CIOpts.Diags = DiagEngine;
  CIOpts.VFS = FS;
  std::shared_ptr<clang::CompilerInvocation> Inv =
      clang::createInvocation(Args, CIOpts);
  if (!Inv || hasErrors(Diags)) {
    if (!hasErrors(Diags))
      Diags.push_back(Diagnostic::error(MainName, "cannot set up clang"));
    return Diags;
  }

  // The driver asks clang to leak its AST and friends at exit, as a command
  // would; a library compiles many shaders in one process.
  Inv->getFrontendOpts().DisableFree = false;
  Inv->getCodeGenOpts().DisableFree = false;
  {
    // The scan reports nothing itself (the compile below reports the rest,
    // and an error limit reached here must not hide a `::` after it).
    clang::CompilerInstance Scan;
    Scan.setInvocation(std::make_shared<clang::CompilerInvocation>(*Inv));
    Scan.createDiagnostics(new clang::IgnoringDiagConsumer(),
                           /*ShouldOwnClient=*/true);
    Scan.getDiagnostics().setSuppressAllDiagnostics(true);
    Scan.createFileManager(FS);
    ScopeTokenScan Action;
    Scan.ExecuteAction(Action);
    if (Action.Found) {
      if (Action.Found->File.empty())
        Action.Found->File = MainName;
      return std::vector<Diagnostic>{*Action.Found};
    }
  }
  clang::CompilerInstance CI;
  CI.setInvocation(Inv);
  CI.createDiagnostics(&Consumer, /*ShouldOwnClient=*/false);
  CI.createFileManager(FS);
  auto Ctx = std::make_unique<llvm::LLVMContext>();
  ShaderInterface Iface;
  ShaderAction Action(Ctx.get(), Iface);
  bool Ran = CI.ExecuteAction(Action);
  std::unique_ptr<llvm::Module> M = Action.takeModule();
  I->Timings.Clang = T0.seconds();
  if (!Ran || !M || hasErrors(Diags)) {
    if (!hasErrors(Diags))
      Diags.push_back(Diagnostic::error(MainName, "clang failed"));
    return Diags;
  }
  for (const Diagnostic &D : Diags)
    if (D.Severity == Diagnostic::Level::Warning)
      I->Warnings.push_back(D);

  Stopwatch T1;
  if (llvm::Error E = canonicalizeShader(*M, Iface))
    return Diagnostic::error(MainName, llvm::toString(std::move(E)));
  I->Timings.Canonicalize = T1.seconds();

  llvm::raw_string_ostream OS(I->Bitcode);
  llvm::WriteBitcodeToFile(*M, OS);
  OS.flush();
  I->IRHash = hashHex(I->Bitcode);
  I->Name = Iface.FunctionName;
  I->Params = Iface.Params;
  return std::shared_ptr<const Shader>(std::make_shared<Shader>(std::move(I)));
}

Status checkParamValues(const Shader &S, const std::vector<double> &Values) {
  if (Values.size() != S.params().size())
    return Diagnostic::error(S.fileName(),
                             "expected " + std::to_string(S.params().size()) +
                                 " parameter values, got " +
                                 std::to_string(Values.size()));
  for (size_t K = 0; K < Values.size(); ++K) {
    const ParamInfo &P = S.params()[K];
    if (!std::isfinite(Values[K]))
      return Diagnostic::error(S.fileName(), "value of parameter '" + P.Name +
                                                 "' is not a finite number");
    if (P.Type == ParamInfo::Kind::Int &&
        (Values[K] != std::floor(Values[K]) || std::fabs(Values[K]) > 2e9))
      return Diagnostic::error(S.fileName(), "value of int parameter '" +
                                                 P.Name +
                                                 "' must be an integer");
    if (P.Type == ParamInfo::Kind::Texture &&
        (Values[K] != std::floor(Values[K]) || Values[K] < 0 ||
         Values[K] > 4e9))
      return Diagnostic::error(S.fileName(), "value of Texture parameter '" +
                                                 P.Name +
                                                 "' is not a texture handle");
  }
  return Ok{};
}

} // namespace shaderjit
