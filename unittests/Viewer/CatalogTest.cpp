//===- CatalogTest.cpp - The viewer's shader folder rules
//------------------===//

#include "Catalog.h"

#include <gtest/gtest.h>

#include <fstream>
#include <functional>

using namespace shaderjit;
using namespace shaderjit::viewer;
namespace fs = std::filesystem;

namespace {

/// The HTTP code F raises, or 0 when it raises none.
int codeOf(const std::function<void()> &F) {
  try {
    F();
  } catch (const HttpError &E) {
    return E.Code;
  }
  return 0;
}

void write(const fs::path &P, const std::string &Text) {
  std::ofstream(P) << Text;
}

/// A shader folder: a good shader, one that does not compile, a symlink
/// out of the folder and one within it, a subfolder, a file that is not
/// a shader and one over 1 MiB.
class CatalogTest : public ::testing::Test {
protected:
  void SetUp() override {
    Base =
        fs::temp_directory_path() /
        ("sj-catalog-" +
         std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
         "-" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(Base);
    Dir = Base / "shaders";
    fs::create_directories(Dir / "sub");
    fs::create_directories(Base / "outside");
    fs::copy_file(fs::path(SHADERJIT_SOURCE_DIR) / "shaders/phong.c",
                  Dir / "good.c");
    fs::copy_file(Dir / "good.c", Dir / "sub" / "inner.c");
    write(Dir / "broken.c", "void broken(Vec *rgb, int i, int j) {\n"
                            "  return 1 +;\n}\n");
    write(Base / "outside" / "secret.c", "// secret\n");
    fs::create_symlink(Base / "outside" / "secret.c", Dir / "escape.c");
    fs::create_symlink(Dir / "good.c", Dir / "alias.c");
    write(Dir / "notes.txt", "not a shader\n");
    write(Dir / "huge.c", std::string((1 << 20) + 1, ' '));
  }
  void TearDown() override { fs::remove_all(Base); }

  fs::path Base, Dir;
};

} // namespace

TEST(CatalogNames, PlainNamesEndingInDotC) {
  for (const char *Good : {"good.c", "a-b_c+1.c", "x.y.c", "A.c"})
    EXPECT_EQ(ShaderCatalog::checkName(Good), "") << Good;
  for (const std::string Bad :
       {std::string(""), std::string(256, 'a'), std::string("/etc/passwd.c"),
        std::string("../good.c"), std::string("a..c"), std::string(".."),
        std::string("sub/inner.c"), std::string("sub\\inner.c"),
        std::string(".hidden.c"), std::string("notes.txt"), std::string(".c"),
        std::string("c"), std::string("good.c\0.txt", 11),
        std::string("%2e%2e.c"), std::string("good.c "),
        std::string("g\xc3\xa9.c")})
    EXPECT_NE(ShaderCatalog::checkName(Bad), "") << Bad;
  EXPECT_EQ(ShaderCatalog::checkName("sub/inner.c"),
            "only files directly in the shader folder can be opened");
  EXPECT_EQ(ShaderCatalog::checkName("../good.c"), "'..' is not allowed");
  EXPECT_EQ(ShaderCatalog::checkName("/x.c"), "absolute paths are not allowed");
}

TEST_F(CatalogTest, ListsShippedShadersThenFilesInsideTheFolder) {
  ShaderCatalog C(Dir.string());
  EXPECT_EQ(C.folder(), fs::canonical(Dir));
  std::vector<std::string> Ids;
  for (const json &E : C.list())
    Ids.push_back(E["id"]);
  ASSERT_FALSE(Ids.empty());
  EXPECT_EQ(Ids.front().rfind("shipped:", 0), 0u);
  for (const char *Want : {"shipped:phong", "file:alias.c", "file:broken.c",
                           "file:good.c", "file:huge.c"})
    EXPECT_NE(std::find(Ids.begin(), Ids.end(), Want), Ids.end()) << Want;
  for (const std::string &Id : Ids)
    for (const char *Not : {"escape", "inner", "notes", "secret"})
      EXPECT_EQ(Id.find(Not), std::string::npos) << Id;
}

TEST_F(CatalogTest, LoadsWhatItListsAndRefusesTheRest) {
  ShaderCatalog C(Dir.string());
  std::string Label;
  auto Good = C.load("file:good.c", Label);
  ASSERT_TRUE(Good);
  EXPECT_EQ(Label, "good.c");
  EXPECT_EQ((*Good)->name(), "Phong");
  ASSERT_TRUE(C.load("file:alias.c", Label));
  ASSERT_TRUE(C.load("shipped:texture", Label));
  EXPECT_EQ(Label, "texture (shipped)");
  // A shader that does not compile: diagnostics under its plain name.
  auto Broken = C.load("file:broken.c", Label);
  ASSERT_FALSE(Broken);
  ASSERT_FALSE(Broken.diagnostics().empty());
  EXPECT_EQ(Broken.diagnostics()[0].str().rfind("broken.c:2:", 0), 0u)
      << Broken.diagnostics()[0].str();

  struct {
    const char *Id;
    int Code;
  } Refused[] = {{"file:../good.c", 400},   {"file:sub/inner.c", 400},
                 {"file:/etc/passwd", 400}, {"file:notes.txt", 400},
                 {"file:.hidden.c", 400},   {"good.c", 400},
                 {"/etc/passwd", 400},      {"file:escape.c", 403},
                 {"file:missing.c", 404},   {"shipped:nope", 404},
                 {"shipped:../phong", 404}, {"file:huge.c", 413}};
  for (const auto &R : Refused)
    EXPECT_EQ(codeOf([&] { (void)C.load(R.Id, Label); }), R.Code) << R.Id;
}

TEST_F(CatalogTest, WithoutAFolderOnlyShippedShaders) {
  ShaderCatalog C("");
  EXPECT_TRUE(C.folder().empty());
  for (const json &E : C.list())
    EXPECT_EQ(E["id"].get<std::string>().rfind("shipped:", 0), 0u);
  std::string Label;
  EXPECT_EQ(codeOf([&] { (void)C.load("file:good.c", Label); }), 404);
  EXPECT_TRUE(C.load("shipped:phong", Label));
  // A folder that does not exist is none.
  EXPECT_TRUE(ShaderCatalog((Base / "nope").string()).folder().empty());
}
