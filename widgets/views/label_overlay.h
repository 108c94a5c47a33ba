#pragma once

#include <QImage>
#include <opencv2/core/mat.hpp>

namespace digihead {

/// `frame` with a RegionLabel mask (CV_8UC1, frame size: 1 safe, 2 unsafe)
/// blended on top in the workbench's safe/unsafe colours: each labelled pixel
/// becomes (1 − opacity)·frame + opacity·colour. A null frame gives the
/// colours on black. Returns an RGB32 image of the mask's size.
QImage labelOverlay(const QImage& frame, const cv::Mat& labels, double opacity);

/// A BGR CV_8UC3 image (e.g. renderValues()) scaled to `frame`'s size with
/// nearest-neighbour cells and blended over it with `opacity`.
QImage imageOverlay(const QImage& frame, const cv::Mat& bgr, double opacity);

}  // namespace digihead
