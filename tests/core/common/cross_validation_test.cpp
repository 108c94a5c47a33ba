#include "common/cross_validation.h"

#include <algorithm>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

namespace digihead {
namespace {

TEST(CrossValidation, FoldsAreFixedBalancedAndSeeded) {
  CrossValidationOptions o;
  const auto a = assignFolds(103, o);
  EXPECT_EQ(a, assignFolds(103, o));
  std::vector<int> size(10, 0);
  for (int f : a) ++size[static_cast<std::size_t>(f)];
  for (int s : size) EXPECT_TRUE(s == 10 || s == 11) << s;
  o.seed = 2;
  EXPECT_NE(a, assignFolds(103, o));
  o.contiguous = true;
  const auto c = assignFolds(20, o);
  EXPECT_EQ(c[0], 0);
  EXPECT_EQ(c[1], 0);
  EXPECT_EQ(c[2], 1);
  EXPECT_EQ(c[19], 9);
  EXPECT_TRUE(std::is_sorted(c.begin(), c.end()));
  o.folds = 1;
  EXPECT_THROW(assignFolds(5, o), std::invalid_argument);
}

}  // namespace
}  // namespace digihead
