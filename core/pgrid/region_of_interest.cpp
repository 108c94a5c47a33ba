#include "pgrid/region_of_interest.h"

#include <cmath>
#include <stdexcept>

namespace digihead {

cv::Rect RegionOfInterest::rect(cv::Size frame) const {
  if (!(left >= 0 && left < right && right <= 1 && top >= 0 && top < bottom && bottom <= 1))
    throw std::invalid_argument("region of interest must satisfy 0 <= left < right <= 1 and 0 <= top < bottom <= 1");
  const int x0 = static_cast<int>(std::floor(left * frame.width)), x1 = static_cast<int>(std::floor(right * frame.width));
  const int y0 = static_cast<int>(std::floor(top * frame.height)), y1 = static_cast<int>(std::floor(bottom * frame.height));
  return {x0, y0, x1 - x0, y1 - y0};
}

}  // namespace digihead
