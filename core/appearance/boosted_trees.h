#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "common/progress.h"

namespace digihead {

/// Gradient-boosted trees from XGBoost (Debian's libxgboost, C API): binary
/// logistic, `hist` splits, the two labels balanced by weight as in
/// RandomForest. Its output is P(safe) in [0, 1], used where the forest's
/// vote share is.
///
/// Why a library: issue 24 measured XGBoost ahead of a plain forest by
/// 1.6–1.8 points at 70 % completeness on held-out CamVid pairs; the ablation
/// in docs/appearance.md measures it against the project's forest.
///
/// Training is deterministic for a seed and thread count (hist, no column or
/// row sampling unless asked); prediction is in place (no DMatrix copy),
/// single-threaded per call and safe to call from several threads at once.
class BoostedTrees {
 public:
  struct Options {
    int rounds = 200;
    int maxDepth = 6;
    double learningRate = 0.1;
    double rowFraction = 0.8;  ///< rows sampled per round
    int bins = 256;            ///< hist bins per feature
    int threads = 0;           ///< training threads; 0 = all cores
    std::uint64_t seed = 1;
  };

  BoostedTrees() = default;

  /// @param samples CV_32FC1, one row per sample; labels 1 = safe, 0 = unsafe
  /// @throws std::invalid_argument for no rows, mismatched sizes or one class;
  ///         std::runtime_error with XGBoost's message; JobCancelled (checked every round)
  static BoostedTrees train(const cv::Mat& samples, const std::vector<std::uint8_t>& labels, const Options& options,
                            const JobControl& job = {});

  bool empty() const { return !m_booster; }
  int featureCount() const { return m_featureCount; }
  int rounds() const { return m_rounds; }

  /// P(safe) of `count` rows of featureCount() floats, `stride` floats apart, into out[0 … count−1].
  void predictRows(const float* rows, std::size_t count, std::size_t stride, float* out) const;

  /// Appends the model (XGBoost's UBJSON, length-prefixed) to `out`.
  void serialise(std::string& out) const;
  /// @throws std::runtime_error describing the fault
  static BoostedTrees deserialise(const std::string& data, std::size_t& pos);

  /// Same serialised model.
  bool operator==(const BoostedTrees& o) const;

 private:
  struct Booster;
  std::shared_ptr<Booster> m_booster;  // immutable after training or loading, so copies share it
  int m_featureCount = 0;
  int m_rounds = 0;
};

}  // namespace digihead
