#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <opencv2/core/mat.hpp>

#include "common/progress.h"

namespace digihead {

/// A random forest of binary classification trees (safe = 1 / unsafe = 0)
/// whose output is the soft vote share: the mean over trees of the safe
/// fraction of the training samples in the leaf a sample reaches.
///
/// Why our own and not cv::ml::RTrees: on this machine RTrees took ≈ 10 s to
/// train 50,000 samples × 16 features × 24 trees and ≈ 60 ms to predict one
/// 640×480 frame's blocks, against the 2 s and 60 frames/s. This one
/// bins every feature once (≤ 64 quantile bins), finds splits from per-node
/// histograms, trains trees in parallel (oneTBB), checks the stop token
/// between trees, and predicts from a flat node array.
///
/// Determinism: tree t draws its rows and candidate features from
/// std::mt19937_64(seed ⊕ t·golden) with hand-written draws (no std
/// distributions), so a seed gives the same forest on every platform and for
/// any number of threads.
class RandomForest {
 public:
  struct Options {
    int trees = 24;
    int maxDepth = 12;
    int minLeaf = 5;             ///< fewest (in-bag) samples in a leaf
    int featuresPerSplit = 0;    ///< candidate features tried per node; 0 = ⌈√F⌉
    double rowFraction = 0.6;    ///< rows drawn (without replacement) per tree
    int bins = 64;               ///< quantile bins per feature (2–256)
    std::uint64_t seed = 1;
  };

  /// One node of the flat tree array: a split (feature ≥ 0; go to `left` if
  /// x[feature] ≤ threshold, else to left + 1) or a leaf (feature = −1; value
  /// = safe share in [0, 1]).
  struct Node {
    std::int32_t feature = -1;
    float threshold = 0;
    std::int32_t left = 0;
    float value = 0;
  };

  RandomForest() = default;

  /// Trains on `samples` (CV_32FC1, one row per sample) with `labels` (one
  /// per row, 1 = safe, 0 = unsafe). Each class gets half the total weight
  /// whatever its count, so an unbalanced sample still gives unbiased votes.
  /// @throws std::invalid_argument for no rows, mismatched sizes, a label
  ///         other than 0/1, or only one class; JobCancelled when stopped
  static RandomForest train(const cv::Mat& samples, const std::vector<std::uint8_t>& labels, const Options& options,
                            const JobControl& job = {});

  bool empty() const { return m_roots.empty(); }
  int featureCount() const { return m_featureCount; }
  int treeCount() const { return static_cast<int>(m_roots.size()); }
  std::size_t nodeCount() const { return m_nodes.size(); }

  /// Soft vote share for one row of featureCount() floats.
  float predict(const float* row) const;
  /// Soft vote share of every row of `samples` (CV_32FC1) into `out` (CV_32FC1, rows × 1).
  void predict(const cv::Mat& samples, cv::Mat& out) const;
  /// Soft vote share of `count` rows of featureCount() floats, `stride` floats
  /// apart, into out[0 … count−1]: bit for bit predict(row) of each row, but
  /// several times faster for many rows (the frame's blocks): rows go in
  /// batches, tree by tree, each walk a fixed number of branch-free steps.
  void predictRows(const float* rows, std::size_t count, std::size_t stride, float* out) const;

  /// Appends the forest to `out` (little-endian binary; see docs/formats.md).
  void serialise(std::string& out) const;
  /// Reads a forest from `data` at `pos` (advanced past it).
  /// @throws std::runtime_error describing the fault (truncated, bad node index)
  static RandomForest deserialise(const std::string& data, std::size_t& pos);

  bool operator==(const RandomForest& o) const;

 private:
  /// Builds m_walk and m_depth from m_nodes (after training and loading).
  void prepareWalk();

  int m_featureCount = 0;
  std::vector<std::int32_t> m_roots;  // index of each tree's root in m_nodes
  std::vector<Node> m_nodes;
  // Derived for predictRows (not serialised, not compared): m_nodes with every
  // leaf looping to itself, and each tree's depth (its longest walk).
  std::vector<Node> m_walk;
  std::vector<std::int32_t> m_depth;
};

}  // namespace digihead
