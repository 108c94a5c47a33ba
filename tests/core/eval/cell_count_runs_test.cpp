#include "eval/cell_count_runs.h"

#include <random>
#include <vector>

#include <gtest/gtest.h>

namespace digihead {
namespace {

TEST(CellCountRuns, OneRunPerStretchOfEqualCells) {
  // Cells: 3 all safe (25), one mixed (10 / 15), 2 all unsafe, 2 empty.
  const std::vector<std::uint16_t> safe{25, 25, 25, 10, 0, 0, 0, 0}, unsafe{0, 0, 0, 15, 25, 25, 0, 0};
  const CellCountRuns r(safe.data(), unsafe.data(), safe.size());
  EXPECT_EQ(r.cells(), 8u);
  EXPECT_EQ(r.runs(), 4u);
  EXPECT_EQ(r.totalSafe(), 85u);
  EXPECT_EQ(r.totalUnsafe(), 65u);
  // Cells 2 … 5 added onto what is there.
  std::vector<std::uint64_t> s(4, 1), u(4, 1);
  r.addTo(2, 6, s.data(), u.data());
  EXPECT_EQ(s, (std::vector<std::uint64_t>{26, 11, 1, 1}));
  EXPECT_EQ(u, (std::vector<std::uint64_t>{1, 16, 26, 26}));
}

TEST(CellCountRuns, AddsExactlyTheCountsOfAnyRange) {
  std::mt19937 rng(5);
  std::vector<std::uint16_t> safe(1000), unsafe(1000);
  for (std::size_t i = 0; i < safe.size(); ++i) {
    // Long stretches with a few odd cells, as masks give.
    safe[i] = static_cast<std::uint16_t>((i / 97) % 2 ? 25 : (rng() % 9 == 0 ? rng() % 26 : 0));
    unsafe[i] = static_cast<std::uint16_t>(25 - safe[i]);
  }
  const CellCountRuns r(safe.data(), unsafe.data(), safe.size());
  EXPECT_LT(r.runs(), 300u);
  for (auto [b, e] : {std::pair<std::size_t, std::size_t>{0, 1000}, {0, 1}, {999, 1000}, {96, 98}, {512, 1000}, {300, 300}}) {
    std::vector<std::uint64_t> s(e - b), u(e - b);
    r.addTo(b, e, s.data(), u.data());
    for (std::size_t i = b; i < e; ++i) {
      ASSERT_EQ(s[i - b], safe[i]) << "cell " << i;
      ASSERT_EQ(u[i - b], unsafe[i]) << "cell " << i;
    }
  }
}

TEST(CellCountRuns, CountsBeyondEightBitsAndRunsBeyondSixteen) {
  // 64×64-px cells hold up to 4,096 pixels; 70,000 equal cells need two runs.
  std::vector<std::uint16_t> safe(70'002, 4096), unsafe(70'002, 0);
  safe[70'001] = 7;
  unsafe[70'001] = 4089;
  const CellCountRuns r(safe.data(), unsafe.data(), safe.size());
  EXPECT_EQ(r.runs(), 3u);
  EXPECT_EQ(r.totalSafe(), 4096u * 70'001 + 7);
  std::vector<std::uint64_t> s(4), u(4);
  r.addTo(69'998, 70'002, s.data(), u.data());
  EXPECT_EQ(s, (std::vector<std::uint64_t>{4096, 4096, 4096, 7}));
  EXPECT_EQ(u, (std::vector<std::uint64_t>{0, 0, 0, 4089}));
}

TEST(CellCountRuns, EmptyAddsNothing) {
  const CellCountRuns r;
  EXPECT_EQ(r.cells(), 0u);
  EXPECT_EQ(r.bytes(), 0u);
  std::uint64_t s = 3, u = 4;
  r.addTo(0, 1, &s, &u);
  EXPECT_EQ(s, 3u);
  EXPECT_EQ(u, 4u);
}

}  // namespace
}  // namespace digihead
