//===- DialectTest.cpp - The invalid-shader corpus ------------------------===//
///
/// Every file in invalid/ breaks one rule of the dialect; EXPECTED holds the
/// diagnostic each must produce, with its line, column and wording.
///
//===----------------------------------------------------------------------===//

#include "shaderjit/Shader.h"

#include "gtest/gtest.h"

#include <fstream>
#include <sstream>

using namespace shaderjit;

namespace {

const std::string CorpusDir = SHADERJIT_TEST_DIR "/invalid";

std::string readFile(const std::string &Path) {
  std::ifstream In(Path);
  std::stringstream SS;
  SS << In.rdbuf();
  return SS.str();
}

struct Expectation {
  std::string File, Diagnostic;
};

void PrintTo(const Expectation &E, std::ostream *OS) { *OS << E.File; }

std::vector<Expectation> loadExpectations() {
  std::vector<Expectation> Out;
  std::ifstream In(CorpusDir + "/EXPECTED");
  std::string Line;
  while (std::getline(In, Line))
    if (!Line.empty())
      Out.push_back({Line.substr(0, Line.find(':')), Line});
  return Out;
}

class DialectTest : public ::testing::TestWithParam<Expectation> {};

TEST_P(DialectTest, RejectedWithTheExpectedDiagnostic) {
  const Expectation &E = GetParam();
  auto S = Shader::compileSource(readFile(CorpusDir + "/" + E.File), E.File);
  ASSERT_FALSE(S) << E.File << " was accepted";
  std::string All;
  bool Found = false;
  for (const Diagnostic &D : S.diagnostics()) {
    All += D.str() + "\n";
    Found |= D.str() == E.Diagnostic;
  }
  EXPECT_TRUE(Found) << "expected: " << E.Diagnostic << "\ngot:\n" << All;
  // The first error is the expected one: nothing earlier confuses the user.
  for (const Diagnostic &D : S.diagnostics())
    if (D.Severity == Diagnostic::Level::Error) {
      EXPECT_EQ(D.str(), E.Diagnostic);
      break;
    }
}

INSTANTIATE_TEST_SUITE_P(Corpus, DialectTest,
                         ::testing::ValuesIn(loadExpectations()),
                         [](const ::testing::TestParamInfo<Expectation> &Info) {
                           std::string N = Info.param.File.substr(
                               0, Info.param.File.size() - 2);
                           for (char &C : N)
                             if (!isalnum(static_cast<unsigned char>(C)))
                               C = '_';
                           return N;
                         });

TEST(DialectCorpusTest, HasAtLeastTwentyCases) {
  EXPECT_GE(loadExpectations().size(), 20u);
}

TEST(DialectCorpusTest, HostFunctionCallIsNamed) {
  auto S = Shader::compileSource(readFile(CorpusDir + "/call_getenv.c"),
                                 "call_getenv.c");
  ASSERT_FALSE(S);
  bool Found = false;
  for (const Diagnostic &D : S.diagnostics())
    Found |= D.str() == "call_getenv.c:7:14: error: call to 'getenv' is not "
                        "allowed: a shader may call only its own functions "
                        "and the shaderjit library";
  EXPECT_TRUE(Found) << S.message();
}

TEST(DialectCorpusTest, IncludingOtherFilesIsImpossible) {
  const char *Src = "#include <math.h>\n"
                    "void S(int i, int j, Vec e, Vec n, Flt d, Matrix v,\n"
                    "       Matrix m, Matrix s, PImageStruct dib) {}\n";
  auto S = Shader::compileSource(Src, "inc.c");
  ASSERT_FALSE(S);
  EXPECT_EQ(S.diagnostics()[0].str(),
            "inc.c:1:10: error: 'math.h' file not found");
}

} // namespace
