//===- Http.cpp - The viewer's request parsing and error answers ----------===//

#include "Http.h"

#include <httplib.h>

#include <cmath>

namespace shaderjit {
namespace viewer {

void raise(int Code, std::string Message,
           std::vector<std::string> Diagnostics) {
  throw HttpError{Code, std::move(Message), std::move(Diagnostics)};
}

std::vector<std::string> diagnosticLines(const std::vector<Diagnostic> &D) {
  std::vector<std::string> Lines;
  for (const Diagnostic &X : D)
    Lines.push_back(X.str());
  return Lines;
}

std::string quote(const std::string &S) {
  std::string Out;
  for (char C : S.substr(0, 64))
    Out += (C >= 0x20 && C < 0x7F) ? C : '?';
  return "'" + Out + (S.size() > 64 ? "...'" : "'");
}

json parseBody(const std::string &Body) {
  int Depth = 0;
  bool InString = false, Escape = false;
  for (char C : Body) {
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
  json J = json::parse(Body, nullptr, /*allow_exceptions=*/false);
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

bool getBool(const json &J, const char *Key, bool Default) {
  auto It = J.find(Key);
  if (It == J.end())
    return Default;
  if (!It->is_boolean())
    raise(400, std::string("\"") + Key + "\" must be true or false");
  return It->get<bool>();
}

void checkSize(long long W, long long H) {
  if (size_t(W) * size_t(H) > MaxViewerPixels)
    raise(400, "the viewer's largest image is 3840x2160 pixels; " +
                   std::to_string(W) + "x" + std::to_string(H) + " is more");
}

void sendJson(httplib::Response &Res, const json &J, int Code) {
  Res.status = Code;
  Res.set_header("Cache-Control", "no-store");
  Res.set_content(J.dump(), "application/json");
}

} // namespace viewer
} // namespace shaderjit
