#pragma once

#include <span>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <opencv2/ml.hpp>

#include "movement/movement_classifier.h"

namespace digihead {

/// A classification tree over the accelerometer features (thesis 4.4):
/// OpenCV's CART (cv::ml::DTrees). Why this one: the thesis used a single
/// decision tree, and CART is the standard single tree; OpenCV's is
/// deterministic for the same data (no random feature sampling), already a
/// dependency, and serialises to text so a model travels inside our model
/// file. It is regularised by depth and minimum leaf size rather than
/// OpenCV's built-in CV pruning (CVFolds > 1 is not supported by OpenCV 4's
/// DTrees); the 10-fold cross-validation is ours (AccelModel).
class DecisionTreeModel {
 public:
  struct Options {
    int maxDepth = 12;
    int minSampleCount = 4;  ///< smallest node OpenCV will split
  };

  /// @param x rows = samples; classes = the movement class of each row
  /// @throws std::invalid_argument for no rows or mismatched sizes
  static DecisionTreeModel fit(const Eigen::MatrixXd& x, const std::vector<MovementClass>& classes, Options o);

  MovementClass predict(std::span<const double> row) const;
  /// OpenCV's YAML of the tree (FileStorage in memory).
  std::string serialise() const;
  /// @throws std::invalid_argument if `text` is not a trained tree
  static DecisionTreeModel deserialise(const std::string& text);
  const Options& options() const { return m_o; }
  /// Features per row the tree was trained on (predict() needs at least these).
  int featureCount() const { return m_featureCount; }

 private:
  Options m_o;
  cv::Ptr<cv::ml::DTrees> m_tree;
  int m_featureCount = 0;
};

}  // namespace digihead
