#include "movement/vector_composition.h"

#include <cmath>
#include <limits>

namespace digihead {

VectorComposition composeVectors(const std::vector<cv::Point2d>& vectors) {
  VectorComposition c;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  c.kept.assign(vectors.size(), false);
  const auto n = static_cast<double>(vectors.size());
  if (vectors.empty()) {
    c.mean = c.stddev = c.result = {nan, nan};
    return c;
  }
  cv::Point2d sum(0, 0);
  for (const auto& v : vectors) sum += v;
  c.mean = sum / n;
  double sx = 0, sy = 0;
  for (const auto& v : vectors) {
    sx += (v.x - c.mean.x) * (v.x - c.mean.x);
    sy += (v.y - c.mean.y) * (v.y - c.mean.y);
  }
  c.stddev = vectors.size() > 1 ? cv::Point2d(std::sqrt(sx / (n - 1)), std::sqrt(sy / (n - 1))) : cv::Point2d(0, 0);
  cv::Point2d keptSum(0, 0);
  for (std::size_t i = 0; i < vectors.size(); ++i) {
    const auto& v = vectors[i];
    const bool keep = std::abs(v.x - c.mean.x) <= c.stddev.x && std::abs(v.y - c.mean.y) <= c.stddev.y;
    c.kept[i] = keep;
    if (keep) {
      keptSum += v;
      ++c.keptCount;
    }
  }
  // On each axis some vector is always within one deviation, but possibly no
  // vector on both axes at once; then there is nothing better than the mean.
  c.result = c.keptCount > 0 ? keptSum / static_cast<double>(c.keptCount) : c.mean;
  return c;
}

}  // namespace digihead
