//===- PlaneTest.cpp - Per-pixel planes on large pages --------------------===//
///
/// \file
/// Unit tests of Plane: large planes are aligned to a large page and
/// offered to the kernel as transparent huge pages; small ones are ordinary
/// vectors; contents survive growth across the threshold.
///
//===----------------------------------------------------------------------===//

#include "shaderjit/Plane.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <cstdio>
#include <fstream>
#include <string>

using namespace shaderjit;

namespace {

/// The system's transparent huge page mode: "always", "madvise", "never",
/// or "" where the kernel has none.
std::string hugePageMode() {
  std::ifstream In("/sys/kernel/mm/transparent_hugepage/enabled");
  std::string Line;
  std::getline(In, Line);
  size_t Open = Line.find('['), Close = Line.find(']');
  if (Open == std::string::npos || Close == std::string::npos)
    return "";
  return Line.substr(Open + 1, Close - Open - 1);
}

/// Whether the mapping that holds Address may be backed by huge pages
/// (its THPeligible line in /proc/self/smaps); -1 when not found.
int hugePageEligible(const void *Address) {
  uintptr_t A = reinterpret_cast<uintptr_t>(Address);
  std::ifstream In("/proc/self/smaps");
  std::string Line;
  bool Inside = false;
  while (std::getline(In, Line)) {
    unsigned long long Lo, Hi;
    if (std::sscanf(Line.c_str(), "%llx-%llx ", &Lo, &Hi) == 2 &&
        Line.find(':') > Line.find('-')) {
      Inside = Lo <= A && A < Hi;
      continue;
    }
    if (Inside && Line.rfind("THPeligible:", 0) == 0)
      return std::stoi(Line.substr(12));
  }
  return -1;
}

TEST(PlaneTest, LargePlanesStartOnALargePage) {
  Plane<float> Large(LargePageBytes / sizeof(float) + 5, 1.5f);
  EXPECT_EQ(reinterpret_cast<uintptr_t>(Large.data()) % LargePageBytes, 0u);
  EXPECT_EQ(Large.back(), 1.5f);
  Plane<double> Small(16, 2.0);
  EXPECT_EQ(Small[15], 2.0);
}

TEST(PlaneTest, ContentsSurviveGrowthPastTheThreshold) {
  Plane<uint32_t> P;
  for (uint32_t K = 0; K < 3 * LargePageBytes / sizeof(uint32_t); ++K)
    P.push_back(K * 2654435761u);
  for (uint32_t K = 0; K < P.size(); ++K)
    ASSERT_EQ(P[K], K * 2654435761u) << K;
  Plane<uint32_t> Copy = P;
  EXPECT_EQ(Copy, P);
  P.clear();
  P.shrink_to_fit();
  EXPECT_EQ(Copy.size(), 3 * LargePageBytes / sizeof(uint32_t));
}

TEST(PlaneTest, LargePlanesAreOfferedHugePages) {
  std::string Mode = hugePageMode();
  if (Mode != "always" && Mode != "madvise")
    GTEST_SKIP() << "transparent huge pages are '" << Mode
                 << "' here: planes keep ordinary pages";
  Plane<char> Large(4 * LargePageBytes, 1);
  EXPECT_EQ(hugePageEligible(Large.data()), 1);
  if (Mode == "madvise") {
    // Without the advice memory of the same size is not eligible, so the
    // check above sees the plane's advice and not the system's default.
    std::vector<char> Plain(4 * LargePageBytes, 1);
    EXPECT_EQ(hugePageEligible(Plain.data()), 0);
  }
}

} // namespace
