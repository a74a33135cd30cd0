//===- Obj.cpp - Wavefront OBJ reader -------------------------------------===//
///
/// \file
/// Reads the geometry of a Wavefront OBJ file into a TriangleMesh:
///  1. `v x y z [w]` and `vn x y z` append to the position and normal lists;
///     `vt`, `vp`, `g`, `o`, `s`, `usemtl`, `mtllib`, `l`, `p` and comments
///     are accepted and ignored; any other statement is an error;
///  2. `f` takes three or more corners of the forms `a`, `a/b`, `a//c` and
///     `a/b/c`; negative indices count back from the latest element; polygons
///     are fanned around their first corner;
///  3. when any face references normals, vertices are de-indexed: each
///     distinct (position, normal) pair becomes one mesh vertex so that
///     Normals aligns with Positions. Corners without a normal in such a file
///     take their face's geometric normal. Without normals, positions are kept
///     as they are and Normals stays empty.
/// Every problem is a diagnostic with the file and line.
///
//===----------------------------------------------------------------------===//

#include "RenderInternal.h"
#include "shaderjit/InputFile.h"
#include "shaderjit/Scene.h"

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string_view>

namespace shaderjit {

namespace {

struct Corner {
  long Position = -1; ///< 0-based
  long Normal = -1;   ///< 0-based, -1 when the corner has none
};

struct Face {
  std::vector<Corner> Corners;
  unsigned Line = 0;
};

class ObjParser {
public:
  ObjParser(std::string Path) : Path(std::move(Path)) {}

  Result<TriangleMesh> parse(std::istream &In);

private:
  std::string Path;
  unsigned LineNo = 0;
  std::vector<Vec3> Positions, Normals;
  std::vector<Face> Faces;
  std::vector<Diagnostic> Diags;

  void error(const std::string &Message, unsigned Column = 0) {
    // A broken file can fail on every line; a screenful is enough.
    if (Diags.size() < 20)
      Diags.push_back(Diagnostic::error(Path, Message, LineNo, Column));
  }
  bool parseNumbers(std::string_view Rest, size_t Min, size_t Max,
                    const char *What, std::vector<double> &Out);
  bool parseIndex(std::string_view Text, size_t Count, const char *What,
                  long &Index);
  void parseFace(std::string_view Rest);
};

std::vector<std::string_view> splitWords(std::string_view S) {
  std::vector<std::string_view> Words;
  size_t P = 0;
  while (P < S.size()) {
    while (P < S.size() && (S[P] == ' ' || S[P] == '\t' || S[P] == '\r'))
      ++P;
    size_t Begin = P;
    while (P < S.size() && S[P] != ' ' && S[P] != '\t' && S[P] != '\r')
      ++P;
    if (P > Begin)
      Words.push_back(S.substr(Begin, P - Begin));
  }
  return Words;
}

bool parseDouble(std::string_view W, double &V) {
  // from_chars does not take a leading '+', which some exporters write.
  if (!W.empty() && W[0] == '+')
    W.remove_prefix(1);
  auto [End, Ec] = std::from_chars(W.data(), W.data() + W.size(), V);
  return Ec == std::errc() && End == W.data() + W.size() && std::isfinite(V);
}

bool ObjParser::parseNumbers(std::string_view Rest, size_t Min, size_t Max,
                             const char *What, std::vector<double> &Out) {
  Out.clear();
  for (std::string_view W : splitWords(Rest)) {
    double V;
    if (!parseDouble(W, V)) {
      error(std::string("'") + std::string(W) + "' is not a finite number in " +
            What);
      return false;
    }
    Out.push_back(V);
  }
  if (Out.size() < Min || Out.size() > Max) {
    error(std::string(What) + " needs " + std::to_string(Min) +
          (Min == Max ? "" : " to " + std::to_string(Max)) + " numbers, got " +
          std::to_string(Out.size()));
    return false;
  }
  return true;
}

bool ObjParser::parseIndex(std::string_view Text, size_t Count,
                           const char *What, long &Index) {
  long V = 0;
  auto [End, Ec] = std::from_chars(Text.data(), Text.data() + Text.size(), V);
  if (Ec != std::errc() || End != Text.data() + Text.size()) {
    error("'" + std::string(Text) + "' is not a valid " + What + " index");
    return false;
  }
  if (V == 0) {
    error(std::string(What) + " index 0 is invalid (OBJ indices start at 1)");
    return false;
  }
  long Resolved = V > 0 ? V - 1 : long(Count) + V;
  if (Resolved < 0 || Resolved >= long(Count)) {
    error(std::string(What) + " index " + std::to_string(V) +
          " is out of range (" + std::to_string(Count) + " " + What +
          (Count == 1 ? "" : "s") + " defined so far)");
    return false;
  }
  Index = Resolved;
  return true;
}

void ObjParser::parseFace(std::string_view Rest) {
  Face F;
  F.Line = LineNo;
  for (std::string_view W : splitWords(Rest)) {
    Corner C;
    size_t S1 = W.find('/');
    std::string_view PosText = W.substr(0, S1);
    if (!parseIndex(PosText, Positions.size(), "vertex", C.Position))
      return;
    if (S1 != std::string_view::npos) {
      size_t S2 = W.find('/', S1 + 1);
      // The texture index (between the slashes) is not used.
      if (S2 != std::string_view::npos) {
        std::string_view NormalText = W.substr(S2 + 1);
        if (NormalText.find('/') != std::string_view::npos) {
          error("malformed face corner '" + std::string(W) + "'");
          return;
        }
        if (!parseIndex(NormalText, Normals.size(), "normal", C.Normal))
          return;
      }
    }
    F.Corners.push_back(C);
  }
  if (F.Corners.size() < 3) {
    error("a face needs at least 3 vertices, got " +
          std::to_string(F.Corners.size()));
    return;
  }
  Faces.push_back(std::move(F));
}

Result<TriangleMesh> ObjParser::parse(std::istream &In) {
  static const char *const Ignored[] = {
      "vt",         "vp",        "g",        "o",      "s",      "usemtl",
      "mtllib",     "l",         "p",        "cstype", "deg",    "bmat",
      "step",       "curv",      "curv2",    "surf",   "parm",   "trim",
      "hole",       "scrv",      "sp",       "end",    "con",    "mg",
      "bevel",      "c_interp",  "d_interp", "lod",    "maplib", "usemap",
      "shadow_obj", "trace_obj", "ctech",    "stech"};
  std::string Line;
  std::vector<double> Numbers;
  while (std::getline(In, Line)) {
    ++LineNo;
    std::string_view L(Line);
    size_t Hash = L.find('#');
    if (Hash != std::string_view::npos)
      L = L.substr(0, Hash);
    std::vector<std::string_view> Words = splitWords(L);
    if (Words.empty())
      continue;
    std::string_view Keyword = Words[0];
    std::string_view Rest =
        L.substr(size_t(Keyword.data() + Keyword.size() - L.data()));
    if (Keyword == "v") {
      if (parseNumbers(Rest, 3, 4, "vertex", Numbers)) {
        double W = Numbers.size() == 4 ? Numbers[3] : 1.0;
        if (W == 0) {
          error("vertex weight w must be nonzero");
          continue;
        }
        Positions.push_back({Numbers[0] / W, Numbers[1] / W, Numbers[2] / W});
      }
    } else if (Keyword == "vn") {
      if (parseNumbers(Rest, 3, 3, "normal", Numbers))
        Normals.push_back({Numbers[0], Numbers[1], Numbers[2]});
    } else if (Keyword == "f") {
      parseFace(Rest);
    } else {
      bool Known = false;
      for (const char *K : Ignored)
        Known |= Keyword == K;
      if (!Known)
        error("unknown statement '" + std::string(Keyword) + "'", 1);
    }
  }
  if (In.bad()) {
    LineNo = 0;
    error("read error");
  }
  if (!Diags.empty())
    return std::move(Diags);
  if (Faces.empty()) {
    LineNo = 0;
    error("no faces");
    return std::move(Diags);
  }
  if (Positions.size() > size_t(UINT32_MAX)) {
    LineNo = 0;
    error("too many vertices");
    return std::move(Diags);
  }

  bool HasNormals = false;
  for (const Face &F : Faces)
    for (const Corner &C : F.Corners)
      HasNormals |= C.Normal >= 0;

  TriangleMesh Mesh;
  auto pushFloat3 = [](std::vector<float> &V, Vec3 P) {
    V.push_back(float(P.X));
    V.push_back(float(P.Y));
    V.push_back(float(P.Z));
  };
  if (!HasNormals) {
    for (const Vec3 &P : Positions)
      pushFloat3(Mesh.Positions, P);
    for (const Face &F : Faces)
      for (size_t K = 1; K + 1 < F.Corners.size(); ++K)
        for (size_t C : {size_t(0), K, K + 1})
          Mesh.Triangles.push_back(uint32_t(F.Corners[C].Position));
    return Mesh;
  }

  // De-index: one mesh vertex per distinct (position, normal) pair. Corners
  // without a normal get a per-face vertex carrying the face normal.
  std::map<std::pair<long, long>, uint32_t> VertexOf;
  for (const Face &F : Faces) {
    Vec3 P0 = Positions[F.Corners[0].Position];
    Vec3 FaceNormal{0, 0, 0};
    for (size_t K = 1; K + 1 < F.Corners.size(); ++K)
      FaceNormal = render::add(
          FaceNormal,
          render::cross(render::sub(Positions[F.Corners[K].Position], P0),
                        render::sub(Positions[F.Corners[K + 1].Position], P0)));
    FaceNormal = render::normalize(FaceNormal);
    std::vector<uint32_t> Ids;
    for (const Corner &C : F.Corners) {
      if (C.Normal >= 0) {
        auto [It, Inserted] = VertexOf.try_emplace(
            {C.Position, C.Normal}, uint32_t(Mesh.Positions.size() / 3));
        if (Inserted) {
          pushFloat3(Mesh.Positions, Positions[C.Position]);
          pushFloat3(Mesh.Normals, Normals[C.Normal]);
        }
        Ids.push_back(It->second);
      } else {
        Ids.push_back(uint32_t(Mesh.Positions.size() / 3));
        pushFloat3(Mesh.Positions, Positions[C.Position]);
        pushFloat3(Mesh.Normals, FaceNormal);
      }
    }
    for (size_t K = 1; K + 1 < Ids.size(); ++K) {
      Mesh.Triangles.push_back(Ids[0]);
      Mesh.Triangles.push_back(Ids[K]);
      Mesh.Triangles.push_back(Ids[K + 1]);
    }
  }
  return Mesh;
}

} // namespace

Result<TriangleMesh> loadObj(const std::string &Path) {
  auto Text = readInputFile(Path, "OBJ file", MaxObjBytes);
  if (!Text)
    return Text.diagnostics();
  std::istringstream In(Text.take());
  ObjParser P(Path);
  return P.parse(In);
}

} // namespace shaderjit
