#include "pgrid/grid_comparison.h"

#include <stdexcept>

#include <opencv2/core.hpp>

namespace digihead {

GridComparison compareGrids(const PGridSet& a, const PGridSet& b, MovementClass c, int cell, double threshold,
                            const RegionOfInterest& roi, const GridWeights& weights) {
  if (a.size() != b.size()) throw std::invalid_argument("the grid sets differ in size");
  const CellLayout layout{a.size(), cell};
  const ThresholdRule rule(threshold);
  GridComparison r;
  r.labelsA = expandCells(classifyCells(a.effectiveCells(c, cell), layout, rule, weights), layout);
  r.labelsB = expandCells(classifyCells(b.effectiveCells(c, cell), layout, rule, weights), layout);
  const cv::Mat& la = r.labelsA;
  const cv::Mat& lb = r.labelsB;
  r.image = cv::Mat(a.size(), CV_8UC3, cv::Scalar(40, 40, 40));
  r.image.setTo(cv::Scalar(255, 0, 0), (la == 1) & (lb != 1));
  r.image.setTo(cv::Scalar(255, 255, 0), (lb == 1) & (la != 1));
  r.image.setTo(cv::Scalar(200, 150, 150), (la == 1) & (lb == 1));
  r.image.setTo(cv::Scalar(255, 0, 255), ((la == 1) & (lb == 2)) | ((la == 2) & (lb == 1)));
  const cv::Rect box = roi.rect(a.size());
  const cv::Mat ra = la(box), rb = lb(box);
  const double area = static_cast<double>(box.area());
  r.differ = static_cast<double>(cv::countNonZero(ra != rb)) / area;
  r.conflict = static_cast<double>(cv::countNonZero(((ra == 1) & (rb == 2)) | ((ra == 2) & (rb == 1)))) / area;
  return r;
}

}  // namespace digihead
