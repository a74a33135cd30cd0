//===- shaderjit/Diagnostic.h - Diagnostics and results ---------*- C++ -*-===//
///
/// \file
/// The public error model: every operation that can fail on user input returns
/// a Result<T>, which holds either a value or the diagnostics that explain why
/// there is none. Nothing in the library aborts the host process on bad input.
///
//===----------------------------------------------------------------------===//
#ifndef SHADERJIT_DIAGNOSTIC_H
#define SHADERJIT_DIAGNOSTIC_H

#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace shaderjit {

struct Diagnostic {
  enum class Level { Note, Warning, Error };
  Level Severity = Level::Error;
  /// Where the problem is; File may name a shader, a scene, an image or a
  /// command-line flag. Line and Column are 1-based, 0 when unknown.
  std::string File;
  unsigned Line = 0;
  unsigned Column = 0;
  std::string Message;

  static Diagnostic error(std::string File, std::string Message,
                          unsigned Line = 0, unsigned Column = 0);
  /// Formats as clang does: "file:line:col: error: message".
  std::string str() const;
};

/// Formats diagnostics one per line.
std::string formatDiagnostics(const std::vector<Diagnostic> &Diags);
bool hasErrors(const std::vector<Diagnostic> &Diags);

/// A value or the diagnostics explaining its absence. Warnings may accompany a
/// value.
template <typename T> class Result {
public:
  Result(T Value) : Value(std::move(Value)) {}
  Result(Diagnostic D) { Diags.push_back(std::move(D)); }
  Result(std::vector<Diagnostic> D) : Diags(std::move(D)) {}

  explicit operator bool() const { return Value.has_value(); }
  T &operator*() { return *Value; }
  const T &operator*() const { return *Value; }
  T *operator->() { return &*Value; }
  const T *operator->() const { return &*Value; }
  T take() { return std::move(*Value); }

  const std::vector<Diagnostic> &diagnostics() const { return Diags; }
  std::vector<Diagnostic> &diagnostics() { return Diags; }
  std::string message() const { return formatDiagnostics(Diags); }

private:
  std::optional<T> Value;
  std::vector<Diagnostic> Diags;
};

/// A Result without a value.
struct Ok {};
using Status = Result<Ok>;

} // namespace shaderjit

#endif // SHADERJIT_DIAGNOSTIC_H
