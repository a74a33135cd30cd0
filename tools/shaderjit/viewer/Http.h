//===- Http.h - The viewer's request parsing and error answers --*- C++ -*-===//
///
/// \file
/// Untrusted JSON bodies in, bounded values or an HttpError out: every
/// malformed request is answered 4xx with {"error": ..., "diagnostics"?}.
///
//===----------------------------------------------------------------------===//
#ifndef SHADERJIT_VIEWER_HTTP_H
#define SHADERJIT_VIEWER_HTTP_H

#include "shaderjit/Diagnostic.h"

#include <nlohmann/json.hpp>

#include <cstddef>
#include <string>
#include <vector>

namespace httplib {
struct Response;
}

namespace shaderjit {
namespace viewer {

using json = nlohmann::json;

/// Thrown by handlers; answered as {"error": Message, "diagnostics": [...]}.
struct HttpError {
  int Code;
  std::string Message;
  std::vector<std::string> Diagnostics;
};

[[noreturn]] void raise(int Code, std::string Message,
                        std::vector<std::string> Diagnostics = {});

std::vector<std::string> diagnosticLines(const std::vector<Diagnostic> &D);

/// A short, printable excerpt of untrusted text for error messages.
std::string quote(const std::string &S);

constexpr size_t MaxBody = 64 * 1024;
constexpr int MaxNesting = 16;
constexpr int MaxSide = 4096;
constexpr size_t MaxViewerPixels = size_t(3840) * 2160;

/// The body as a JSON object; nesting deeper than MaxNesting is refused
/// before the parser sees it.
json parseBody(const std::string &Body);

std::string getString(const json &J, const char *Key, size_t MaxLength);
long long getInteger(const json &J, const char *Key, long long Lo,
                     long long Hi);
/// J[Key] as a boolean, Default when absent.
bool getBool(const json &J, const char *Key, bool Default);
/// Refuses images over MaxViewerPixels.
void checkSize(long long W, long long H);

void sendJson(httplib::Response &Res, const json &J, int Code = 200);

} // namespace viewer
} // namespace shaderjit

#endif
