//===- ToolTest.cpp - The shaderjit command line --------------------------===//

#include "gtest/gtest.h"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sys/wait.h>
#include <unistd.h>

namespace {

struct RunResult {
  int Status = -1;
  std::string Output; ///< stdout and stderr together
};

/// Runs the tool in Dir (or here) with Args, through the shell.
RunResult runIn(const std::string &Dir, const std::string &Args) {
  std::string Cmd = (Dir.empty() ? "" : "cd '" + Dir + "' && ") + "'" +
                    SHADERJIT_TOOL + "' " + Args + " 2>&1";
  RunResult R;
  FILE *P = popen(Cmd.c_str(), "r");
  if (!P)
    return R;
  char Buf[4096];
  size_t N;
  while ((N = fread(Buf, 1, sizeof(Buf), P)) > 0)
    R.Output.append(Buf, N);
  int St = pclose(P);
  R.Status = WIFEXITED(St) ? WEXITSTATUS(St) : 128 + WTERMSIG(St);
  return R;
}

RunResult run(const std::string &Args) { return runIn("", Args); }

const std::string Corpus = SHADERJIT_SOURCE_DIR "/unittests/Frontend/invalid";

TEST(ToolTest, CheckRejectsEveryCorpusShaderWithItsDiagnostic) {
  std::ifstream In(Corpus + "/EXPECTED");
  std::string Line;
  unsigned Count = 0;
  while (std::getline(In, Line)) {
    std::string File = Line.substr(0, Line.find(':'));
    // Run from the corpus folder so the file name matches the diagnostic.
    RunResult R = runIn(Corpus, "check " + File);
    EXPECT_EQ(R.Status, 1) << File << "\n" << R.Output;
    EXPECT_NE(R.Output.find(Line), std::string::npos)
        << File << ": expected " << Line << "\ngot\n"
        << R.Output;
    ++Count;
  }
  EXPECT_GE(Count, 20u);
}

TEST(ToolTest, CheckAcceptsPhong) {
  RunResult R = run("check " SHADERJIT_SOURCE_DIR "/shaders/phong.c");
  EXPECT_EQ(R.Status, 0) << R.Output;
  EXPECT_NE(R.Output.find("ok (Phong, 10 control parameters)"),
            std::string::npos);
}

TEST(ToolTest, InfoListsParameters) {
  RunResult R = run("info " SHADERJIT_SOURCE_DIR "/shaders/phong.c");
  EXPECT_EQ(R.Status, 0) << R.Output;
  EXPECT_NE(R.Output.find("specular         double  20         [1, 200]"),
            std::string::npos)
      << R.Output;
}

TEST(ToolTest, EverySubcommandHasHelp) {
  for (const char *Sub : {"info", "check", "render"}) {
    RunResult R = run(std::string(Sub) + " --help");
    EXPECT_EQ(R.Status, 0) << Sub;
    EXPECT_NE(R.Output.find("Usage"), std::string::npos) << R.Output;
  }
}

TEST(ToolTest, BadCommandLinesExitNonZeroWithAMessage) {
  RunResult R = run("render --width -3");
  EXPECT_EQ(R.Status, 2) << R.Output;
  EXPECT_NE(R.Output.find("--width"), std::string::npos) << R.Output;
  R = run("frobnicate");
  EXPECT_EQ(R.Status, 2) << R.Output;
  R = run("info /nonexistent.c");
  EXPECT_EQ(R.Status, 1) << R.Output;
  EXPECT_NE(R.Output.find("/nonexistent.c: error: cannot read shader file"),
            std::string::npos)
      << R.Output;
  // An endless input is refused at its size limit, not read forever.
  R = run("check /dev/zero");
  EXPECT_EQ(R.Status, 1) << R.Output;
  EXPECT_NE(R.Output.find("/dev/zero: error: cannot read shader file: it is "
                          "larger than 1 MiB"),
            std::string::npos)
      << R.Output;
}

TEST(ToolTest, RenderWritesTheDefaultScene) {
  auto Dir = std::filesystem::temp_directory_path() /
             ("sj-tool-" + std::to_string(::getpid()));
  std::filesystem::create_directories(Dir);
  std::string Png = (Dir / "default.png").string();
  RunResult R = run("render -o '" + Png + "' --width 64 --height 48");
  EXPECT_EQ(R.Status, 0) << R.Output;
  EXPECT_TRUE(std::filesystem::exists(Png));
  EXPECT_GT(std::filesystem::file_size(Png), 100u);
  R = run("render -o '" + Png + "' --set floor.nosuch=1");
  EXPECT_EQ(R.Status, 1) << R.Output;
  EXPECT_NE(R.Output.find("has no parameter 'nosuch'"), std::string::npos)
      << R.Output;
  std::filesystem::remove_all(Dir);
}

} // namespace
