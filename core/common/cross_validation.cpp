#include "common/cross_validation.h"

#include <algorithm>
#include <random>
#include <stdexcept>
#include <utility>

namespace digihead {

std::vector<int> assignFolds(std::size_t rows, const CrossValidationOptions& o) {
  if (o.folds < 2) throw std::invalid_argument("cross-validation needs at least 2 folds");
  std::vector<int> fold(rows);
  const auto k = static_cast<std::size_t>(o.folds);
  if (o.contiguous) {
    for (std::size_t i = 0; i < rows; ++i) fold[i] = static_cast<int>(i * k / std::max<std::size_t>(rows, 1));
    return fold;
  }
  std::vector<std::size_t> order(rows);
  for (std::size_t i = 0; i < rows; ++i) order[i] = i;
  std::mt19937_64 rng(o.seed);
  for (std::size_t i = rows; i > 1; --i) {
    const std::size_t j = static_cast<std::size_t>(rng() % i);  // bias ≤ rows/2⁶⁴: irrelevant
    std::swap(order[i - 1], order[j]);
  }
  for (std::size_t p = 0; p < rows; ++p) fold[order[p]] = static_cast<int>(p % k);
  return fold;
}

}  // namespace digihead
