//===- BenchTest.cpp - Smoke test of shaderjit bench ----------------------===//
///
/// \file
/// Runs `shaderjit bench --quick` on a tiny image through the built tool and
/// checks results.json: every column for every parameter of Phong and
/// Texture in both modes, every ratio finite and positive, every exact-mode
/// row verified bit for bit, and the latency and target sections present.
///
//===----------------------------------------------------------------------===//

#include "gtest/gtest.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sys/wait.h>

namespace {

using Json = nlohmann::json;

/// Runs Cmd through the shell; returns the exit status and the output.
int runCommand(const std::string &Cmd, std::string &Output) {
  FILE *P = popen((Cmd + " 2>&1").c_str(), "r");
  if (!P)
    return -1;
  char Buf[4096];
  size_t N;
  while ((N = fread(Buf, 1, sizeof(Buf), P)) > 0)
    Output.append(Buf, N);
  int St = pclose(P);
  return WIFEXITED(St) ? WEXITSTATUS(St) : 128 + WTERMSIG(St);
}

void expectStats(const Json &S, const std::string &Where) {
  for (const char *K : {"median", "min", "max"}) {
    ASSERT_TRUE(S.contains(K) && S[K].is_number()) << Where << "." << K;
    double V = S[K].get<double>();
    EXPECT_TRUE(std::isfinite(V) && V >= 0) << Where << "." << K << " = " << V;
  }
  EXPECT_LE(S["min"].get<double>(), S["median"].get<double>()) << Where;
  EXPECT_LE(S["median"].get<double>(), S["max"].get<double>()) << Where;
  EXPECT_GE(S["runs"].get<int>(), 1) << Where;
}

void expectPositive(const Json &Row, const char *Key,
                    const std::string &Where) {
  ASSERT_TRUE(Row.contains(Key) && Row[Key].is_number()) << Where << "." << Key;
  double V = Row[Key].get<double>();
  EXPECT_TRUE(std::isfinite(V) && V > 0) << Where << "." << Key << " = " << V;
}

TEST(BenchTest, QuickRunReportsEveryColumnForEveryParameter) {
  std::string Dir =
      (std::filesystem::temp_directory_path() / "shaderjit-benchtest-XXXXXX")
          .string();
  ASSERT_NE(mkdtemp(Dir.data()), nullptr);
  std::string Output;
  int Status = runCommand(std::string("'") + SHADERJIT_TOOL +
                              "' bench --quick --width 48 --height 36 "
                              "--runs 3 --out '" +
                              Dir + "'",
                          Output);
  ASSERT_EQ(Status, 0) << Output;

  std::ifstream In(Dir + "/results.json");
  ASSERT_TRUE(In.good()) << Output;
  Json R = Json::parse(In);
  EXPECT_TRUE(std::filesystem::exists(Dir + "/results.md"));
  if (R["figures"]["made"].get<bool>()) {
    EXPECT_TRUE(std::filesystem::exists(Dir + "/figure7.png"));
    EXPECT_TRUE(std::filesystem::exists(Dir + "/figure8.png"));
  }

  const std::map<std::string, size_t> ParamCounts = {{"phong", 10},
                                                     {"texture", 18}};
  ASSERT_EQ(R["resolutions"].size(), 1u);
  const Json &Res = R["resolutions"][0];
  EXPECT_EQ(Res["width"].get<int>(), 48);
  EXPECT_EQ(Res["height"].get<int>(), 36);
  EXPECT_GT(Res["pixels"].get<int>(), 0);
  std::set<std::string> Seen;
  for (const Json &Sh : Res["shaders"]) {
    std::string Name = Sh["shader"];
    Seen.insert(Name);
    ASSERT_TRUE(ParamCounts.count(Name)) << Name;
    ASSERT_EQ(Sh["rows"].size(), ParamCounts.at(Name)) << Name;
    for (const Json &Row : Sh["rows"]) {
      std::string Where = Name + "." + Row["param"].get<std::string>();
      if (Name == "texture")
        expectPositive(Row, "paper_ratio", Where);
      for (const char *Mode : {"exact", "fast"}) {
        ASSERT_TRUE(Row.contains(Mode)) << Where;
        const Json &M = Row[Mode];
        std::string W = Where + "." + Mode;
        for (const char *K : {"original_ms", "loader_ms", "reader_ms"})
          expectStats(M[K], W + "." + K);
        for (const char *K : {"ratio", "loader_over_original", "floor_ms",
                              "reader_over_floor", "reader_min_over_floor"})
          expectPositive(M, K, W);
        for (const char *K : {"bytes_per_pixel", "reader_input_bytes"})
          EXPECT_TRUE(M.contains(K) && M[K].is_number_unsigned()) << W << K;
        EXPECT_TRUE(M["unspecialized"].is_boolean()) << W;
        EXPECT_TRUE(M["reader_is_original"].is_boolean()) << W;
      }
      ASSERT_TRUE(Row["exact"]["verified"].is_boolean()) << Where;
      EXPECT_TRUE(Row["exact"]["verified"].get<bool>()) << Where;
      ASSERT_TRUE(Row["fast"]["max_abs_error"].is_number()) << Where;
      EXPECT_TRUE(std::isfinite(Row["fast"]["max_abs_error"].get<double>()))
          << Where;
    }
  }
  EXPECT_EQ(Seen.size(), 2u);

  // Specialization latency by phase, per parameter and mode.
  ASSERT_EQ(R["specialization"].size(), 2u);
  for (const Json &Sp : R["specialization"]) {
    std::string Name = Sp["shader"];
    EXPECT_GT(Sp["frontend"]["clang_ms"].get<double>(), 0) << Name;
    EXPECT_GE(Sp["frontend"]["canonicalize_ms"].get<double>(), 0) << Name;
    ASSERT_EQ(Sp["params"].size(), ParamCounts.at(Name)) << Name;
    for (const Json &P : Sp["params"])
      for (const char *Mode : {"exact", "fast"})
        for (const char *K :
             {"analysis_ms", "optimize_ms", "link_ms", "total_ms"})
          EXPECT_TRUE(P[Mode][K].is_number() && P[Mode][K].get<double>() >= 0)
              << Name << "." << P["param"] << "." << Mode << "." << K;
  }
  for (const char *K : {"cold_ms", "warm_memory_ms", "disk_ms"})
    expectStats(R["latency"][K], std::string("latency.") + K);
  EXPECT_GE(R["latency"]["disk_hits"].get<int>(), 1);
  EXPECT_EQ(R["latency"]["disk_compiles"].get<int>(), 0);
  EXPECT_TRUE(R["latency"]["disk_verified"].get<bool>());
  EXPECT_GT(R["bandwidth"]["floor_gbs"].get<double>(), 0);
  ASSERT_TRUE(R["targets"].is_array());
  EXPECT_FALSE(R["targets"].empty());
  for (const Json &T : R["targets"])
    EXPECT_TRUE(T["met"].is_boolean() && T["measured"].is_number()) << T;

  std::filesystem::remove_all(Dir);
}

} // namespace
