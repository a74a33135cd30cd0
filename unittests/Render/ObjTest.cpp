//===- ObjTest.cpp - Wavefront OBJ reader tests ---------------------------===//
///
/// \file
/// loadObj on small files the tests write: positions only, normals in every
/// corner form, negative indices, ignored statements, and the diagnostics of
/// malformed files (file and line).
///
//===----------------------------------------------------------------------===//

#include "RenderTestUtil.h"

#include "shaderjit/Scene.h"

using namespace shaderjit;
using namespace shaderjit::testing;

namespace {

const char *CubeWithoutNormals = R"(# a unit cube
mtllib cube.mtl
o Cube
v -1 -1 -1
v  1 -1 -1
v  1  1 -1
v -1  1 -1
v -1 -1  1
v  1 -1  1
v  1  1  1
v -1  1  1
vt 0 0
vt 1 0
g faces
usemtl Material
s off
f 1 4 3 2
f 5 6 7 8
f 1 2 6 5
f 2 3 7 6
f 3 4 8 7
f 4 1 5 8
)";

TEST(ObjTest, PositionsOnlyFansQuads) {
  TempDir T;
  Result<TriangleMesh> M = loadObj(T.write("cube.obj", CubeWithoutNormals));
  ASSERT_TRUE(bool(M)) << M.message();
  EXPECT_EQ(M->Positions.size(), 8u * 3);
  EXPECT_TRUE(M->Normals.empty());
  ASSERT_EQ(M->Triangles.size(), 12u * 3);
  // f 1 4 3 2 fans into (1 4 3) (1 3 2), 0-based.
  std::vector<uint32_t> First(M->Triangles.begin(), M->Triangles.begin() + 6);
  EXPECT_EQ(First, (std::vector<uint32_t>{0, 3, 2, 0, 2, 1}));
  EXPECT_EQ(M->Positions[3 * 6 + 0], 1.0f);
  EXPECT_EQ(M->Positions[3 * 6 + 2], 1.0f);
}

TEST(ObjTest, NormalsAreDeIndexed) {
  TempDir T;
  // Two triangles sharing an edge; every corner form that carries a normal.
  const char *Text = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n"
                     "vt 0 0\nvt 1 1\n"
                     "vn 0 0 1\nvn 0.6 0 0.8\n"
                     "f 1//1 2//1 3//2\n"
                     "f 1/1/1 3/2/2 4/1/1\n";
  Result<TriangleMesh> M = loadObj(T.write("n.obj", Text));
  ASSERT_TRUE(bool(M)) << M.message();
  // Distinct (position, normal) pairs: (1,1) (2,1) (3,2) (4,1).
  EXPECT_EQ(M->Positions.size(), 4u * 3);
  EXPECT_EQ(M->Normals.size(), M->Positions.size());
  EXPECT_EQ(M->Triangles, (std::vector<uint32_t>{0, 1, 2, 0, 2, 3}));
  EXPECT_EQ(M->Normals[2 * 3 + 0], 0.6f);
  EXPECT_EQ(M->Normals[2 * 3 + 2], 0.8f);
  EXPECT_EQ(M->Normals[3 * 3 + 2], 1.0f);
}

TEST(ObjTest, SamePositionDifferentNormalsDuplicates) {
  TempDir T;
  const char *Text = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\n"
                     "vn 0 0 -1\nvn 0 -1 0\n"
                     "f 1//1 3//1 2//1\n"
                     "f 1//2 2//2 4//2\n";
  Result<TriangleMesh> M = loadObj(T.write("d.obj", Text));
  ASSERT_TRUE(bool(M)) << M.message();
  EXPECT_EQ(M->Positions.size(), 6u * 3);
  EXPECT_EQ(M->Normals.size(), 6u * 3);
  EXPECT_EQ(M->Positions[3 * 3 + 0], 0.0f) << "vertex 1 appears twice";
  EXPECT_EQ(M->Normals[3 * 3 + 1], -1.0f);
}

TEST(ObjTest, NegativeIndicesAndSlashForms) {
  TempDir T;
  const char *Text = "v 0 0 0\nv 1 0 0\nv 0 1 0\n"
                     "vt 0 0\n"
                     "f -3/1 -2/1 -1/1\n"
                     "v 5 5 5\n"
                     "f 1 2 -1\n";
  Result<TriangleMesh> M = loadObj(T.write("neg.obj", Text));
  ASSERT_TRUE(bool(M)) << M.message();
  EXPECT_TRUE(M->Normals.empty());
  EXPECT_EQ(M->Triangles, (std::vector<uint32_t>{0, 1, 2, 0, 1, 3}));
}

TEST(ObjTest, CornersWithoutNormalsTakeTheFaceNormal) {
  TempDir T;
  const char *Text = "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nvn 1 0 0\n"
                     "f 1 2 3\n"
                     "f 1//1 3//1 4//1\n";
  Result<TriangleMesh> M = loadObj(T.write("mixed.obj", Text));
  ASSERT_TRUE(bool(M)) << M.message();
  ASSERT_EQ(M->Normals.size(), M->Positions.size());
  // The first face (counter-clockwise in xy) has normal +z.
  EXPECT_FLOAT_EQ(M->Normals[2], 1.0f);
  EXPECT_FLOAT_EQ(M->Normals[3 * 3 + 0], 1.0f);
}

struct BadObj {
  const char *Text;
  unsigned Line;
  const char *Needle;
};

TEST(ObjTest, MalformedFilesNameFileAndLine) {
  const BadObj Cases[] = {
      {"v 0 0 0\nv 1 0\n", 2, "vertex needs 3 to 4 numbers"},
      {"v 0 0 0\nv a 0 0\n", 2, "'a' is not a finite number"},
      {"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n", 4,
       "vertex index 9 is out of range"},
      {"v 0 0 0\nv 1 0 0\nv 0 1 0\n\nf 1 2 -4\n", 5, "out of range"},
      {"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n", 4, "index 0 is invalid"},
      {"v 0 0 0\nv 1 0 0\nf 1 2\n", 3, "at least 3 vertices"},
      {"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1//1 2//1 3//1\n", 4,
       "normal index 1 is out of range"},
      {"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 x 3\n", 4,
       "'x' is not a valid vertex index"},
      {"v 0 0 0\nvn 0 0\n", 2, "normal needs 3 numbers"},
      {"v 0 0 0\nbogus 1 2\n", 2, "unknown statement 'bogus'"},
      {"v 0 0 nan\n", 1, "not a finite number"},
  };
  TempDir T;
  for (const BadObj &C : Cases) {
    std::string Path = T.write("bad.obj", C.Text);
    Result<TriangleMesh> M = loadObj(Path);
    ASSERT_FALSE(bool(M)) << C.Text;
    const Diagnostic &D = M.diagnostics().at(0);
    EXPECT_EQ(D.File, Path);
    EXPECT_EQ(D.Line, C.Line) << C.Text;
    EXPECT_NE(D.Message.find(C.Needle), std::string::npos)
        << D.str() << "\nexpected: " << C.Needle;
  }
}

TEST(ObjTest, EmptyAndMissingFiles) {
  TempDir T;
  Result<TriangleMesh> Empty =
      loadObj(T.write("empty.obj", "# nothing\nv 1 2 3\n"));
  ASSERT_FALSE(bool(Empty));
  EXPECT_TRUE(mentions(Empty.diagnostics(), "no faces"));

  std::string Missing = T.file("missing.obj");
  Result<TriangleMesh> M = loadObj(Missing);
  ASSERT_FALSE(bool(M));
  EXPECT_EQ(M.diagnostics()[0].File, Missing);
  EXPECT_TRUE(mentions(M.diagnostics(), "cannot read OBJ file"));

  Result<TriangleMesh> Dir = loadObj(T.Path.string());
  ASSERT_FALSE(bool(Dir));
  EXPECT_TRUE(mentions(Dir.diagnostics(), "directory"));
}

TEST(ObjTest, WindowsLineEndingsAndPlusSigns) {
  TempDir T;
  Result<TriangleMesh> M = loadObj(
      T.write("crlf.obj", "v +0 0 0\r\nv 1 0 0\r\nv 0 1e0 0\r\nf 1 2 3\r\n"));
  ASSERT_TRUE(bool(M)) << M.message();
  EXPECT_EQ(M->Triangles.size(), 3u);
  EXPECT_EQ(M->Positions[7], 1.0f);
}

} // namespace
