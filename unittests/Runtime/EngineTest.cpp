//===- EngineTest.cpp - Specializations cached in memory and on disk ------===//

#include "RuntimeTestUtil.h"

#include "shaderjit/Check.h"

#include <fstream>
#include <thread>

using namespace shaderjit;
using namespace shaderjit::testutil;

namespace {

EngineOptions inDir(const std::string &Dir) {
  EngineOptions O;
  O.CacheDir = Dir;
  return O;
}

/// Loader then reader output for `specular` on a synthetic span.
std::vector<double> runSpecular(const Specialization &S, double Specular) {
  const SmallScene &Sc = smallScene();
  PixelSpan Span = gatherPixels(Sc.G, 1);
  std::vector<double> V = phong()->defaultValues();
  CacheBuffer Cache = S.allocateCache(Span.size());
  ColourPlanes C;
  S.runLoader(Span, makeUniforms(Sc.G.Objects[0], V), Cache, C);
  V[3] = Specular;
  S.runReader(Span, makeUniforms(Sc.G.Objects[0], V), Cache, C);
  std::vector<double> Out(C.Rf.begin(), C.Rf.end());
  Out.insert(Out.end(), C.Gf.begin(), C.Gf.end());
  return Out;
}

TEST(EngineTest, SecondRequestComesFromMemory) {
  Engine E(inDir(freshDir("mem")));
  auto S = phong();
  auto A = E.specialize(*S, {"ks"});
  auto B = E.specialize(*S, {"ks"});
  ASSERT_TRUE(A && B);
  EXPECT_EQ(A->get(), B->get());
  EXPECT_EQ(E.stats().Compiles, 1u);
  EXPECT_EQ(E.stats().MemoryHits, 1u);
}

TEST(EngineTest, KeyIsOrderInsensitiveAndNamesEverything) {
  auto S = phong();
  std::string K1 = Engine::cacheKey(*S, {"kd", "ks"}, {});
  EXPECT_EQ(K1, Engine::cacheKey(*S, {"ks", "kd"}, {}));
  EXPECT_NE(K1, Engine::cacheKey(*S, {"ks"}, {}));
  KernelConfig Fast;
  Fast.Fast = true;
  EXPECT_NE(K1, Engine::cacheKey(*S, {"kd", "ks"}, Fast));
  KernelConfig LLVMInterleave;
  LLVMInterleave.Interleave = 1;
  EXPECT_NE(K1, Engine::cacheKey(*S, {"kd", "ks"}, LLVMInterleave));
  EXPECT_NE(K1.find(S->irHash()), std::string::npos);
  EXPECT_NE(K1.find("llvm-19"), std::string::npos);
}

TEST(EngineTest, DiskCacheServesAnotherEngine) {
  std::string Dir = freshDir("disk");
  auto S = phong();
  std::vector<double> Want;
  {
    Engine A(inDir(Dir));
    auto Sp = A.specialize(*S, {"specular"});
    ASSERT_TRUE(Sp) << Sp.message();
    Want = runSpecular(**Sp, 42);
    EXPECT_EQ(A.stats().Compiles, 1u);
  }
  Engine B(inDir(Dir));
  auto Sp = B.specialize(*S, {"specular"});
  ASSERT_TRUE(Sp) << Sp.message();
  EXPECT_EQ(B.stats().DiskHits, 1u);
  EXPECT_EQ(B.stats().Compiles, 0u);
  // kd*diffuse + ambient, the logarithm of n_dot_h inside pow as a
  // double-double, and two tests of n_dot_h as booleans.
  EXPECT_EQ((*Sp)->info().BytesPerPixel, 26u);
  EXPECT_EQ(runSpecular(**Sp, 42), Want);
}

TEST(EngineTest, AReaderThatIsTheOriginalSharesTheOriginalsCode) {
  std::string Dir = freshDir("shared");
  auto T =
      Shader::compileSource(*Shader::shippedSource("texture"), "texture.c");
  ASSERT_TRUE(T) << T.message();
  const SmallScene &Sc = smallScene();
  PixelSpan Span = gatherPixels(Sc.G, 1);
  std::vector<double> U = makeUniforms(Sc.G.Objects[0], (*T)->defaultValues());
  ColourPlanes Want, Got;
  {
    Engine E(inDir(Dir));
    auto Orig = E.original(**T);
    ASSERT_TRUE(Orig) << Orig.message();
    ASSERT_TRUE((*Orig)->run(Span, U, Want));
    // scale_x moves the noise's every lookup: the reader is the original.
    auto Sp = E.specialize(**T, {"scale_x"});
    ASSERT_TRUE(Sp) << Sp.message();
    ASSERT_TRUE((*Sp)->info().ReaderIsOriginal);
    // Nothing compiled: the original kernel's code serves.
    EXPECT_EQ((*Sp)->info().Timings.Optimize, 0.0);
    EXPECT_EQ((*Sp)->info().Timings.Link, 0.0);
    CacheBuffer Cache = (*Sp)->allocateCache(Span.size());
    ASSERT_TRUE((*Sp)->runLoader(Span, U, Cache, Got));
    ASSERT_TRUE((*Sp)->runReader(Span, U, Cache, Got));
    EXPECT_TRUE(comparePlanes(Want, Got).exact());
    // Reassociation changes the original, so that one compiles its own.
    SpecializeOptions Re;
    Re.Kernel.Reassociate = true;
    auto R = E.specialize(**T, {"scale_x"}, Re);
    ASSERT_TRUE(R) << R.message();
    EXPECT_GT((*R)->info().Timings.Link, 0.0);
  }
  // The shared code went to disk under the reader's name, and serves.
  Engine B(inDir(Dir));
  auto Sp = B.specialize(**T, {"scale_x"});
  ASSERT_TRUE(Sp) << Sp.message();
  EXPECT_EQ(B.stats().DiskHits, 1u);
  EXPECT_EQ(B.stats().Compiles, 0u);
  CacheBuffer Cache = (*Sp)->allocateCache(Span.size());
  ColourPlanes Again;
  ASSERT_TRUE((*Sp)->runLoader(Span, U, Cache, Again));
  ASSERT_TRUE((*Sp)->runReader(Span, U, Cache, Again));
  EXPECT_TRUE(comparePlanes(Want, Again).exact());
}

/// Damages the one entry in Dir with F, then checks that a new engine
/// ignores it, rebuilds, and leaves a valid entry behind.
template <typename Damage>
void checkDamaged(const std::string &Name, Damage F) {
  std::string Dir = freshDir(Name);
  auto S = phong();
  std::vector<double> Want;
  {
    Engine A(inDir(Dir));
    auto Sp = A.specialize(*S, {"specular"});
    ASSERT_TRUE(Sp);
    Want = runSpecular(**Sp, 7);
  }
  std::string Path =
      Engine(inDir(Dir)).cachePath(Engine::cacheKey(*S, {"specular"}, {}));
  ASSERT_TRUE(std::filesystem::exists(Path));
  F(Path);
  {
    Engine B(inDir(Dir));
    auto Sp = B.specialize(*S, {"specular"});
    ASSERT_TRUE(Sp) << Sp.message();
    EXPECT_EQ(B.stats().DiskRejects, 1u) << Name;
    EXPECT_EQ(B.stats().Compiles, 1u) << Name;
    EXPECT_EQ(runSpecular(**Sp, 7), Want);
  }
  Engine C(inDir(Dir));
  ASSERT_TRUE(C.specialize(*S, {"specular"}));
  EXPECT_EQ(C.stats().DiskHits, 1u) << Name << ": not rewritten";
}

TEST(EngineTest, CorruptedEntryIsIgnoredAndRebuilt) {
  checkDamaged("corrupt", [](const std::string &Path) {
    std::fstream F(Path, std::ios::in | std::ios::out | std::ios::binary);
    F.seekg(0, std::ios::end);
    auto Size = F.tellg();
    F.seekp(Size / 2);
    char C = 0x5a;
    F.write(&C, 1);
  });
}

TEST(EngineTest, TruncatedEntryIsIgnoredAndRebuilt) {
  checkDamaged("truncated", [](const std::string &Path) {
    std::filesystem::resize_file(Path, std::filesystem::file_size(Path) / 2);
  });
}

TEST(EngineTest, EntryForAnotherKeyIsIgnored) {
  checkDamaged("stale", [](const std::string &Path) {
    // Put an entry made for another key at this key's path.
    std::string Dir = std::filesystem::path(Path).parent_path().string();
    auto S = phong();
    Engine Other(inDir(freshDir("other")));
    std::string OtherKey = Engine::cacheKey(*S, {"ks"}, {});
    ASSERT_TRUE(Other.specialize(*S, {"ks"}));
    std::filesystem::copy_file(
        Other.cachePath(OtherKey), Path,
        std::filesystem::copy_options::overwrite_existing);
  });
}

TEST(EngineTest, GarbageFileIsIgnored) {
  checkDamaged("garbage", [](const std::string &Path) {
    std::ofstream(Path, std::ios::trunc) << "not a cache entry";
  });
}

TEST(EngineTest, UnknownParameterIsADiagnostic) {
  Engine E(inDir(freshDir("unknown")));
  auto R = E.specialize(*phong(), {"glossiness"});
  ASSERT_FALSE(R);
  EXPECT_NE(R.message().find("no control parameter 'glossiness'"),
            std::string::npos);
  EXPECT_FALSE(E.specialize(*phong(), {}));
}

TEST(EngineTest, TwoSessionsOnTwoThreadsShareOneEngine) {
  Engine E(inDir(freshDir("threads")));
  const SmallScene &Sc = smallScene();
  std::atomic<int> Failures{0};
  auto Work = [&](size_t Obj, std::vector<std::string> Params) {
    SessionOptions O;
    O.Asynchronous = false;
    Session S(E, Sc.G, Sc.Objects, O);
    if (!S.renderAll() || !S.selectObject(Obj)) {
      ++Failures;
      return;
    }
    std::mt19937 Rng{unsigned(Obj)};
    for (const std::string &P : Params) {
      if (!S.selectParams({P}) || !S.waitForSpecialization()) {
        ++Failures;
        continue;
      }
      for (int K = 0; K < 3; ++K) {
        double V = std::uniform_real_distribution<double>(0.1, 0.9)(Rng);
        if (!S.setValue(P, V) ||
            S.lastFrame().Source == FrameSource::Original ||
            !matchesOriginal(S, Obj))
          ++Failures;
      }
    }
  };
  std::vector<std::string> Params = {"red", "ks", "kd", "ambient", "green"};
  std::thread T1(Work, 1, Params), T2(Work, 2, Params);
  T1.join();
  T2.join();
  EXPECT_EQ(Failures.load(), 0);
  // Both sessions asked for the same five specializations: compiled once.
  EXPECT_EQ(E.stats().Compiles, 5u);
}

} // namespace
