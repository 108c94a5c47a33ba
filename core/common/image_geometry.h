#pragma once

#include <opencv2/core/types.hpp>

namespace digihead {

/// The image centre, defined once for the whole project: pixel centres sit on
/// integer coordinates, so a W×H image's centre is ((W−1)/2, (H−1)/2) — for
/// 640×480, (319.5, 239.5). Movement shifts, dots, class bands and the
/// synthetic truth all measure from this point.
inline cv::Point2d imageCentre(cv::Size size) { return {(size.width - 1) / 2.0, (size.height - 1) / 2.0}; }

}  // namespace digihead
