#include "accel/tids.h"

#include <cmath>
#include <random>
#include <vector>

#include <gtest/gtest.h>

namespace digihead {
namespace {

const std::vector<double> kFigure15Data = {10, 12, 9, 5, 11, 15, 20, 23, 20, 18, 19, 18};

Tids figure15() {
  Tids t(8);
  for (double x : kFigure15Data) t.append(x);  // one at a time, as a recorder would
  return t;
}

TEST(Tids, ReproducesFigure15) {
  const Tids t = figure15();
  const std::vector<double> expected = {10, 22, 31, 36, 47, 62, 82, 105, 20, 38, 57, 75};
  EXPECT_EQ(t.entries(), expected);
  EXPECT_EQ(t.entry(4), 47);  // Figure 16: 10 + 12 + 9 + 5 + 11
}

TEST(Tids, Figure17SumWithinOneBlock) {
  const Tids t = figure15();
  EXPECT_EQ(t.entry(6) - t.entry(3), 46);
  EXPECT_EQ(t.sum(4, 6), 46);  // 11 + 15 + 20
}

TEST(Tids, Figure18SumAcrossTwoBlocks) {
  const Tids t = figure15();
  EXPECT_EQ(t.entry(10) + t.entry(7) - t.entry(5), 100);
  EXPECT_EQ(t.sum(6, 10), 100);  // 20 + 23 + 20 + 18 + 19
}

TEST(Tids, WindowsStartingOnABlockBoundaryAndWholeStream) {
  const Tids t = figure15();
  EXPECT_EQ(t.sum(0, 0), 10);
  EXPECT_EQ(t.sum(8, 11), 75);
  EXPECT_EQ(t.sum(0, 11), 180);
  EXPECT_EQ(t.sum(7, 8), 43);
}

TEST(Tids, EveryWindowMatchesANaiveSumForManyBlockSizes) {
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> v(-50, 50);
  std::vector<double> x(300);
  for (double& e : x) e = v(rng);  // integers: every sum is exact, so compare with ==
  for (int n : {1, 2, 3, 7, 8, 64, 1000}) {
    Tids t(n);
    t.append(x);
    for (int j = 0; j < 300; j += 3)
      for (int a = j; a < 300; a += 5) {
        double naive = 0;
        for (int i = j; i <= a; ++i) naive += x[static_cast<std::size_t>(i)];
        ASSERT_EQ(t.sum(j, a), naive) << "n=" << n << " j=" << j << " a=" << a;
      }
  }
}

TEST(Tids, CheckedSumRejectsWindowsOutsideTheStream) {
  const Tids t = figure15();
  EXPECT_THROW((void)t.sumChecked(-1, 3), std::out_of_range);
  EXPECT_THROW((void)t.sumChecked(5, 4), std::out_of_range);
  EXPECT_THROW((void)t.sumChecked(0, 12), std::out_of_range);
  EXPECT_EQ(t.sumChecked(4, 6), 46);
  EXPECT_THROW(Tids(0), std::invalid_argument);
}

// 10 hours at 100 Hz of a lateral reading with a gravity-sized bias: the block
// bound keeps every window sum as precise as a short stream's, while an
// unblocked prefix sum (one block as long as the stream) loses ~3 orders of
// magnitude by the end of the drive.
TEST(Tids, TenHourStreamKeepsWindowSumsPrecise) {
  const std::size_t n = 10u * 3600u * 100u;
  std::vector<double> x(n);
  // 9.81 ± 3 m/s², pseudo-random but cheap to generate (a multiplicative hash).
  for (std::size_t i = 0; i < n; ++i) x[i] = 9.81 + static_cast<double>((i * 2654435761u) % 100003u) * (6.0 / 100003) - 3;
  Tids blocked(Tids::kDefaultBlockSize);
  blocked.append(x);
  Tids unblocked(static_cast<int>(n));
  unblocked.append(x);
  double worstBlocked = 0, worstUnblocked = 0;
  for (std::size_t end = n - 1; end > n - 200000; end -= 997) {
    for (int len : {5, 50, 200, 5000}) {
      const std::size_t j = end - static_cast<std::size_t>(len) + 1;
      long double exact = 0;
      for (std::size_t i = j; i <= end; ++i) exact += x[i];
      const auto a = static_cast<std::int64_t>(end), b = static_cast<std::int64_t>(j);
      worstBlocked = std::max(worstBlocked, std::abs(static_cast<double>(blocked.sum(b, a) - exact)));
      worstUnblocked = std::max(worstUnblocked, std::abs(static_cast<double>(unblocked.sum(b, a) - exact)));
    }
  }
  EXPECT_LT(worstBlocked, 1e-9);     // the m/s² sums are good to far better than any sensor
  EXPECT_GT(worstUnblocked, 1e-8);   // why the blocks exist
  // Windows over thousands of blocks go through the double-double block prefix.
  long double exact = 0;
  for (std::size_t i = 17; i < n - 3; ++i) exact += x[i];
  EXPECT_NEAR(blocked.sum(17, static_cast<std::int64_t>(n - 4)), static_cast<double>(exact), 1e-6);
}

}  // namespace
}  // namespace digihead
