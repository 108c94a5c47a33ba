#pragma once

#include <QImage>
#include <opencv2/core/mat.hpp>

namespace digihead {

/// cv::Mat (CV_8UC1 grey or CV_8UC3 BGR) → QImage, deep copy. The one place
/// where the two image types meet.
QImage toQImage(const cv::Mat& mat);

}  // namespace digihead
