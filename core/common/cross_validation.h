#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace digihead {

/// How rows are split into folds.
struct CrossValidationOptions {
  int folds = 10;
  std::uint64_t seed = 1;  ///< fixed: the same folds on every run and platform
  /// false: rows shuffled (mt19937_64 Fisher–Yates, our own so it is the same
  /// on every standard library) and dealt round-robin, as usual for k-fold;
  /// true: contiguous runs of frames per fold, which keeps neighbouring
  /// (near-duplicate) frames out of each other's test folds.
  bool contiguous = false;
};

/// Fold of each row (0 … folds−1). @throws std::invalid_argument for folds < 2
std::vector<int> assignFolds(std::size_t rows, const CrossValidationOptions& o);

}  // namespace digihead
