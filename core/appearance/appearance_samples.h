#pragma once

#include <cstdint>
#include <random>
#include <vector>

#include <opencv2/core/mat.hpp>

namespace digihead {

/// Training samples of the appearance classifier: feature rows of labelled
/// blocks, at most `capPerLabel` per label (safe, unsafe), kept by seeded
/// reservoir sampling so that every labelled block offered has the same
/// chance to stay whatever the order of frames. The two labels are balanced
/// by weight in training (RandomForest), so the cap is all that is needed
/// for speed. Adding is deterministic for a given seed and order.
class AppearanceSamples {
 public:
  explicit AppearanceSamples(int featureCount, std::size_t capPerLabel = 25000, std::uint64_t seed = 1);

  /// Offers every labelled block of a frame: `features` one row per block
  /// (BlockFeatures::compute), `blockLabels` CV_8UC1 RegionLabel per block
  /// (blockTrainingLabels); kUnannotated blocks are skipped.
  /// @throws std::invalid_argument for mismatched sizes
  /// `group` (the frame's position in training) and `prior` (the grid value
  /// it saw: CV_32FC1 block map, NaN or empty = 0.5) travel with each kept
  /// row, for the out-of-fold calibration (appearance_calibration.h).
  void addFrame(const cv::Mat& features, const cv::Mat& blockLabels, int group = 0, const cv::Mat& prior = {});
  /// Offers one sample; label 1 = safe, 0 = unsafe.
  void add(const float* row, int label, int group = 0, float prior = 0.5f);

  std::size_t safeCount() const { return m_rows[1].size() / static_cast<std::size_t>(m_featureCount); }
  std::size_t unsafeCount() const { return m_rows[0].size() / static_cast<std::size_t>(m_featureCount); }
  std::size_t size() const { return safeCount() + unsafeCount(); }
  /// How many of each label were offered (before the cap).
  std::size_t offered(int label) const { return m_offered[label ? 1 : 0]; }
  int featureCount() const { return m_featureCount; }

  /// All kept samples (unsafe ones first) and their labels (0/1).
  cv::Mat matrix() const;
  std::vector<std::uint8_t> labels() const;
  /// Per kept row, in matrix() order: its group and the grid value it saw.
  std::vector<int> groups() const;
  std::vector<float> priors() const;

 private:
  int m_featureCount;
  std::size_t m_cap;
  std::mt19937_64 m_rng;
  std::vector<float> m_rows[2];
  std::vector<int> m_groups[2];
  std::vector<float> m_priors[2];
  std::size_t m_offered[2] = {0, 0};
};

}  // namespace digihead
